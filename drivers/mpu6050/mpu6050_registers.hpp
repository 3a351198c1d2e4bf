// kinema — MPU-6050 register map: "MPU-6000 and MPU-6050 Register Map and
// Descriptions", InvenSense RM-MPU-6000A-00 rev 4.2 (2013). Section numbers
// below are of that document; register numbers are decimal as printed there.
// The MPU-9250 keeps this map (RM-MPU-9250A-00 rev 1.6) and adds a few
// registers: see drivers/mpu9250/mpu9250_registers.hpp.
#pragma once
#include <cstdint>

namespace kinema::mpu6050 {

/// 7-bit I2C address with AD0 low / high (Product Specification PS-MPU-6000A-00 rev 3.4 §9.2).
inline constexpr uint8_t kAddressAd0Low = 0x68;
inline constexpr uint8_t kAddressAd0High = 0x69;

namespace reg {
inline constexpr uint8_t kSmplrtDiv = 0x19;    ///< 25, §4.2: rate = gyro output rate / (1 + div)
inline constexpr uint8_t kConfig = 0x1A;       ///< 26, §4.3: DLPF_CFG [2:0]
inline constexpr uint8_t kGyroConfig = 0x1B;   ///< 27, §4.4: FS_SEL [4:3]
inline constexpr uint8_t kAccelConfig = 0x1C;  ///< 28, §4.5: AFS_SEL [4:3]
inline constexpr uint8_t kFifoEn = 0x23;       ///< 35, §4.6
inline constexpr uint8_t kIntPinCfg = 0x37;    ///< 55, §4.14
inline constexpr uint8_t kIntEnable = 0x38;    ///< 56, §4.15
inline constexpr uint8_t kIntStatus = 0x3A;    ///< 58, §4.16: cleared when read
inline constexpr uint8_t kAccelXoutH = 0x3B;   ///< 59..64, §4.17, big-endian
inline constexpr uint8_t kGyroXoutH = 0x43;    ///< 67..72, §4.19, big-endian
inline constexpr uint8_t kSignalPathReset = 0x68;  ///< 104, §4.26
inline constexpr uint8_t kUserCtrl = 0x6A;     ///< 106, §4.27
inline constexpr uint8_t kPwrMgmt1 = 0x6B;     ///< 107, §4.28
inline constexpr uint8_t kPwrMgmt2 = 0x6C;     ///< 108, §4.29
inline constexpr uint8_t kFifoCountH = 0x72;   ///< 114, §4.30 (FIFO_COUNTL = 115)
inline constexpr uint8_t kFifoRW = 0x74;       ///< 116, §4.31
inline constexpr uint8_t kWhoAmI = 0x75;       ///< 117, §4.32
}  // namespace reg

/// WHO_AM_I reads the upper 6 bits of the address, 0x68 (§4.32).
inline constexpr uint8_t kWhoAmIValue = 0x68;
/// FIFO size, bytes (PS-MPU-6000A-00 §7.17).
inline constexpr uint16_t kFifoBytes = 1024;
/// Reset values that are not 0x00 (§3): PWR_MGMT_1 = 0x40 (SLEEP).
inline constexpr uint8_t kPwrMgmt1ResetValue = 0x40;

namespace bits {
// PWR_MGMT_1 (§4.28)
inline constexpr uint8_t kDeviceReset = 0x80;
inline constexpr uint8_t kSleep = 0x40;
inline constexpr uint8_t kClkselPllXGyro = 0x01;  ///< recommended clock source (§4.28)
// SIGNAL_PATH_RESET (§4.26): gyro, accel, temp signal paths
inline constexpr uint8_t kResetAllSignalPaths = 0x07;
// USER_CTRL (§4.27)
inline constexpr uint8_t kUserFifoEn = 0x40;
inline constexpr uint8_t kUserFifoReset = 0x04;
// FIFO_EN (§4.6)
inline constexpr uint8_t kFifoXgEn = 0x40;
inline constexpr uint8_t kFifoYgEn = 0x20;
inline constexpr uint8_t kFifoZgEn = 0x10;
inline constexpr uint8_t kFifoAccelEn = 0x08;
inline constexpr uint8_t kFifoAccelGyro = kFifoXgEn | kFifoYgEn | kFifoZgEn | kFifoAccelEn;
// INT_ENABLE / INT_STATUS (§4.15, §4.16)
inline constexpr uint8_t kFifoOflowInt = 0x10;
inline constexpr uint8_t kDataRdyInt = 0x01;
// INT_PIN_CFG (§4.14): active high push-pull 50 us pulse when all clear.
inline constexpr uint8_t kI2cBypassEn = 0x02;
// GYRO_CONFIG FS_SEL / ACCEL_CONFIG AFS_SEL field position (§4.4, §4.5)
inline constexpr int kFullScaleShift = 3;
inline constexpr uint8_t kDlpfCfgMask = 0x07;
}  // namespace bits

/// Full-scale ranges by FS_SEL / AFS_SEL value (§4.4, §4.5).
inline constexpr float kAccelRangesG[4] = {2.0f, 4.0f, 8.0f, 16.0f};
inline constexpr float kGyroRangesDps[4] = {250.0f, 500.0f, 1000.0f, 2000.0f};
/// Gyroscope bandwidth by DLPF_CFG 0..6, Hz (§4.3 table; the accelerometer's
/// is within 4 Hz of it). DLPF_CFG 0 and 7 run the gyroscope at 8 kHz.
inline constexpr float kDlpfGyroBandwidthHz[7] = {256.0f, 188.0f, 98.0f, 42.0f, 20.0f, 10.0f, 5.0f};
/// Gyroscope output rate with the DLPF on (DLPF_CFG 1..6), Hz (§4.2).
inline constexpr float kInternalRateHz = 1000.0f;
/// Wait after DEVICE_RESET and after SIGNAL_PATH_RESET, us (§4.28 / the
/// "Reset" note in §4.26 recommend 100 ms).
inline constexpr int64_t kResetWaitUs = 100000;

}  // namespace kinema::mpu6050
