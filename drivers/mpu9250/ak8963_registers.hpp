// kinema — AK8963 magnetometer inside the MPU-9250: AKM "AK8963 3-axis
// electronic compass" datasheet MS1356-E-02 (2013) §8 (register map) and the
// MPU-9250 Product Specification PS-MPU-9250A-01 §9.1 (axis orientation).
// Reached directly on the host bus once the MPU-9250's INT_PIN_CFG.BYPASS_EN
// is set.
#pragma once
#include <cstdint>

namespace kinema::ak8963 {

inline constexpr uint8_t kAddress = 0x0C;  ///< CAD1 = CAD0 = 0 in the MPU-9250

namespace reg {
inline constexpr uint8_t kWia = 0x00;    ///< §8.3.1 device ID
inline constexpr uint8_t kSt1 = 0x02;    ///< §8.3.3 DRDY [0], DOR [1]
inline constexpr uint8_t kHxl = 0x03;    ///< §8.3.4 HXL..HZH 0x03..0x08, little-endian int16
inline constexpr uint8_t kSt2 = 0x09;    ///< §8.3.5 HOFL [3], BITM [4]; reading it ends the data read
inline constexpr uint8_t kCntl1 = 0x0A;  ///< §8.3.6 BIT [4], MODE [3:0]
inline constexpr uint8_t kCntl2 = 0x0B;  ///< §8.3.7 SRST [0]
inline constexpr uint8_t kAsax = 0x10;   ///< §8.3.11 ASAX..ASAZ 0x10..0x12 (fuse ROM)
}  // namespace reg

inline constexpr uint8_t kWiaValue = 0x48;

namespace bits {
inline constexpr uint8_t kSt1Drdy = 0x01;
inline constexpr uint8_t kSt2Hofl = 0x08;
inline constexpr uint8_t kCntl2Srst = 0x01;
inline constexpr uint8_t kCntl1Bit16 = 0x10;
inline constexpr uint8_t kModePowerDown = 0x00;
inline constexpr uint8_t kModeContinuous2 = 0x06;  ///< 100 Hz
inline constexpr uint8_t kModeFuseRom = 0x0F;
}  // namespace bits

/// 16-bit output: 0.15 uT per LSB (§5.3 "Magnetic sensor specifications").
inline constexpr float kUtPerLsb16 = 0.15f;
/// Sensitivity adjustment Hadj = H * ((ASA - 128) * 0.5 / 128 + 1) (§8.3.11).
inline constexpr float kAsaOffset = 128.0f;
inline constexpr float kAsaHalfRange = 256.0f;
/// Wait after a mode change, us (§6.3: at least 100 us).
inline constexpr int64_t kModeChangeWaitUs = 100;

}  // namespace kinema::ak8963
