// kinema — MPU-9250: "MPU-9250 Register Map and Descriptions" RM-MPU-9250A-00
// rev 1.6 (2015) and "MPU-9250 Product Specification" PS-MPU-9250A-01 rev 1.1.
// The accelerometer/gyroscope map is the MPU-6050's (drivers/mpu6050/
// mpu6050_registers.hpp: same addresses and fields); these are the differences.
#pragma once
#include <cstdint>

namespace kinema::mpu9250 {

namespace reg {
inline constexpr uint8_t kAccelConfig2 = 0x1D;  ///< 29: ACCEL_FCHOICE_B [3], A_DLPF_CFG [2:0]
}  // namespace reg

/// WHO_AM_I of the MPU-9250 (RM register 117); 0x73 is the MPU-9255.
inline constexpr uint8_t kWhoAmIValue = 0x71;
inline constexpr uint8_t kWhoAmIValue9255 = 0x73;
/// FIFO size, bytes (PS §3.1 "512 byte FIFO").
inline constexpr uint16_t kFifoBytes = 512;
/// PWR_MGMT_1 reset value 0x01 (RM §4: CLKSEL auto, not asleep).
inline constexpr uint8_t kPwrMgmt1ResetValue = 0x01;

/// Gyroscope bandwidth by DLPF_CFG 0..6 with FCHOICE_B = 00, Hz (RM register
/// 26 table); DLPF_CFG 0 and 7 run the gyroscope at 8 kHz.
inline constexpr float kDlpfGyroBandwidthHz[7] = {250.0f, 184.0f, 92.0f, 41.0f, 20.0f, 10.0f, 5.0f};
/// Accelerometer bandwidth by A_DLPF_CFG 0..6 with ACCEL_FCHOICE_B = 0, Hz
/// (RM register 29 table); index for index close to the gyroscope's.
inline constexpr float kDlpfAccelBandwidthHz[7] = {218.1f, 218.1f, 99.0f, 44.8f, 21.2f, 10.2f, 5.05f};

}  // namespace kinema::mpu9250
