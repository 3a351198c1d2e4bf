// kinema — AK09916 magnetometer inside the ICM-20948: AKM "AK09916C 3-axis
// electronic compass" datasheet (2016) §9 (register map, names as there),
// reached through the ICM-20948's own I2C master (DS-000189 rev 1.3, bank 3
// I2C_SLVx registers). Axis orientation: DS-000189 §12 "Orientation of axes":
// the magnetometer's x is the accelerometer's x, its y and z point the
// other way.
#pragma once
#include <cstdint>

namespace kinema::ak09916 {

inline constexpr uint8_t kAddress = 0x0C;  ///< fixed on the ICM-20948's auxiliary bus

namespace reg {
inline constexpr uint8_t kWia1 = 0x00;   ///< company ID, 0x48
inline constexpr uint8_t kWia2 = 0x01;   ///< device ID, 0x09
inline constexpr uint8_t kSt1 = 0x10;    ///< DRDY [0], DOR [1]
inline constexpr uint8_t kHxl = 0x11;    ///< HXL..HZH 0x11..0x16, little-endian int16
inline constexpr uint8_t kTmps = 0x17;   ///< dummy register between the data and ST2
inline constexpr uint8_t kSt2 = 0x18;    ///< HOFL [3]; reading it ends the data read
inline constexpr uint8_t kCntl2 = 0x31;  ///< MODE [4:0]
inline constexpr uint8_t kCntl3 = 0x32;  ///< SRST [0]
}  // namespace reg

inline constexpr uint8_t kWia1Value = 0x48;
inline constexpr uint8_t kWia2Value = 0x09;

namespace bits {
inline constexpr uint8_t kSt1Drdy = 0x01;
inline constexpr uint8_t kSt1Dor = 0x02;
inline constexpr uint8_t kSt2Hofl = 0x08;
inline constexpr uint8_t kCntl3Srst = 0x01;
inline constexpr uint8_t kModePowerDown = 0x00;
}  // namespace bits

/// Continuous measurement modes (CNTL2.MODE) and their rates, fastest first.
struct ContinuousMode {
  uint8_t mode;
  float rate_hz;
};
inline constexpr ContinuousMode kContinuousModes[4] = {{0x08, 100.0f}, {0x06, 50.0f}, {0x04, 20.0f}, {0x02, 10.0f}};

/// ST1 through ST2 in one read: ST1, HXL..HZH, TMPS, ST2. Reading ST2 last
/// releases the data registers for the next measurement (§9.4.3).
inline constexpr uint8_t kReadLength = reg::kSt2 - reg::kSt1 + 1;
/// Offsets in that read.
inline constexpr int kSt1Offset = 0, kDataOffset = 1, kSt2Offset = kReadLength - 1;
/// Sensitivity: 0.15 uT per LSB (§6.4 "Magnetic sensor specifications").
inline constexpr float kUtPerLsb = 0.15f;
/// Wait after a soft reset, us (§8.2: the reset completes within 100 us;
/// 1 ms leaves room for the I2C master's own scheduling).
inline constexpr int64_t kResetWaitUs = 1000;

}  // namespace kinema::ak09916
