// kinema — ICM-20948 register map: TDK InvenSense "ICM-20948 World's Lowest
// Power 9-Axis MEMS MotionTracking Device" datasheet DS-000189 rev 1.3
// (2017): its register map (banks 0..3 chosen by REG_BANK_SEL) and the
// bank 0 and bank 2 register descriptions, cited below by register name.
#pragma once
#include <cstdint>

namespace kinema::icm20948 {

inline constexpr uint8_t kAddressAd0Low = 0x68;
inline constexpr uint8_t kAddressAd0High = 0x69;

/// A register is a bank and an address within it.
struct Register {
  uint8_t bank;
  uint8_t address;
};

/// REG_BANK_SEL is at 0x7F in every bank; USER_BANK is bits [5:4].
inline constexpr uint8_t kRegBankSel = 0x7F;
inline constexpr int kBankShift = 4;

namespace reg {
// Bank 0
inline constexpr Register kWhoAmI{0, 0x00};
inline constexpr Register kUserCtrl{0, 0x03};     ///< FIFO_EN [6], I2C_MST_EN [5]
inline constexpr Register kPwrMgmt1{0, 0x06};     ///< DEVICE_RESET [7], SLEEP [6], CLKSEL [2:0]
inline constexpr Register kPwrMgmt2{0, 0x07};     ///< DISABLE_ACCEL [5:3], DISABLE_GYRO [2:0]
inline constexpr Register kIntPinCfg{0, 0x0F};     ///< BYPASS_EN [1]
inline constexpr Register kI2cMstStatus{0, 0x17}; ///< I2C_SLV4_DONE [6], I2C_SLV4_NACK [4], I2C_SLV0_NACK [0]; cleared on read
inline constexpr Register kIntEnable1{0, 0x11};   ///< RAW_DATA_0_RDY_EN [0]
inline constexpr Register kIntEnable2{0, 0x12};   ///< FIFO_OVERFLOW_EN [4:0]
inline constexpr Register kIntStatus1{0, 0x1A};   ///< RAW_DATA_0_RDY_INT [0], cleared on read
inline constexpr Register kIntStatus2{0, 0x1B};   ///< FIFO_OVERFLOW_INT [4:0], cleared on read
inline constexpr Register kAccelXoutH{0, 0x2D};   ///< 0x2D..0x32, then GYRO_XOUT_H 0x33..0x38
inline constexpr Register kExtSlvSensData00{0, 0x3B};  ///< .._23 at 0x52: what the I2C master read
inline constexpr Register kFifoEn1{0, 0x66};      ///< SLV_3..0_FIFO_EN [3:0]
inline constexpr Register kFifoEn2{0, 0x67};      ///< ACCEL_FIFO_EN [4], GYRO_Z/Y/X [3:1], TEMP [0]
inline constexpr Register kFifoRst{0, 0x68};      ///< FIFO_RESET [4:0]: assert, then de-assert
inline constexpr Register kFifoMode{0, 0x69};     ///< 0 = stream (oldest overwritten)
inline constexpr Register kFifoCountH{0, 0x70};   ///< FIFO_CNT[12:8] in [4:0]; FIFO_COUNTL at 0x71
inline constexpr Register kFifoRW{0, 0x72};
// Bank 2
inline constexpr Register kGyroSmplrtDiv{2, 0x00};   ///< ODR = 1.1 kHz / (1 + div)
inline constexpr Register kGyroConfig1{2, 0x01};     ///< DLPFCFG [5:3], FS_SEL [2:1], FCHOICE [0]
inline constexpr Register kAccelSmplrtDiv1{2, 0x10}; ///< div [11:8]
inline constexpr Register kAccelSmplrtDiv2{2, 0x11}; ///< div [7:0]; ODR = 1.125 kHz / (1 + div)
inline constexpr Register kAccelConfig{2, 0x14};     ///< DLPFCFG [5:3], FS_SEL [2:1], FCHOICE [0]
// Bank 3: the auxiliary I2C master (the AK09916 hangs on it)
inline constexpr Register kI2cMstCtrl{3, 0x01};      ///< I2C_MST_P_NSR [4], I2C_MST_CLK [3:0]
inline constexpr Register kI2cSlv0Addr{3, 0x03};     ///< I2C_SLV0_RNW [7], I2C_ID_0 [6:0]
inline constexpr Register kI2cSlv0Reg{3, 0x04};
inline constexpr Register kI2cSlv0Ctrl{3, 0x05};     ///< I2C_SLV0_EN [7], I2C_SLV0_LENG [3:0]
inline constexpr Register kI2cSlv4Addr{3, 0x13};     ///< I2C_SLV4_RNW [7], I2C_ID_4 [6:0]
inline constexpr Register kI2cSlv4Reg{3, 0x14};
inline constexpr Register kI2cSlv4Ctrl{3, 0x15};     ///< I2C_SLV4_EN [7]: one transaction, then cleared
inline constexpr Register kI2cSlv4Do{3, 0x16};
inline constexpr Register kI2cSlv4Di{3, 0x17};
}  // namespace reg

inline constexpr uint8_t kWhoAmIValue = 0xEA;
/// FIFO size, bytes (the datasheet's feature list: "512-byte FIFO").
inline constexpr uint16_t kFifoBytes = 512;
inline constexpr uint8_t kFifoCountHighMask = 0x1F;
/// Reset value of PWR_MGMT_1 (PWR_MGMT_1 description): SLEEP set, CLKSEL = 1.
inline constexpr uint8_t kPwrMgmt1ResetValue = 0x41;

namespace bits {
inline constexpr uint8_t kDeviceReset = 0x80;
inline constexpr uint8_t kClkselAuto = 0x01;
inline constexpr uint8_t kUserFifoEn = 0x40;
inline constexpr uint8_t kUserI2cMstEn = 0x20;
inline constexpr uint8_t kI2cSlvRnw = 0x80;    ///< I2C_SLVx_ADDR: read
inline constexpr uint8_t kI2cSlvEn = 0x80;     ///< I2C_SLVx_CTRL: enable
inline constexpr uint8_t kI2cMstPNsr = 0x10;   ///< stop between reads (the AK09916 needs no repeated start)
/// I2C_MST_CLK = 7: 345.6 kHz, the datasheet's setting for a 400 kHz bus.
inline constexpr uint8_t kI2cMstClk400k = 0x07;
inline constexpr uint8_t kI2cSlv4Done = 0x40;
inline constexpr uint8_t kI2cSlv4Nack = 0x10;
inline constexpr uint8_t kI2cSlv0Nack = 0x01;
inline constexpr uint8_t kSlv0FifoEn = 0x01;
inline constexpr uint8_t kRawDataRdyEn = 0x01;
inline constexpr uint8_t kFifoOverflowAll = 0x1F;
inline constexpr uint8_t kFifoResetAll = 0x1F;
inline constexpr uint8_t kFifoAccelGyro = 0x10 | 0x08 | 0x04 | 0x02;
inline constexpr uint8_t kFchoice = 0x01;  ///< DLPF on
inline constexpr int kFullScaleShift = 1;
inline constexpr int kDlpfShift = 3;
inline constexpr uint8_t kAccelDivHighMask = 0x0F;
}  // namespace bits

inline constexpr float kAccelRangesG[4] = {2.0f, 4.0f, 8.0f, 16.0f};
inline constexpr float kGyroRangesDps[4] = {250.0f, 500.0f, 1000.0f, 2000.0f};
/// Gyroscope 3-dB bandwidth by GYRO_DLPFCFG 0..7 with FCHOICE = 1, Hz (GYRO_CONFIG_1 table).
inline constexpr float kGyroBandwidthHz[8] = {196.6f, 151.8f, 119.5f, 51.2f, 23.9f, 11.6f, 5.7f, 361.4f};
/// Accelerometer 3-dB bandwidth by ACCEL_DLPFCFG 0..7 with FCHOICE = 1, Hz (ACCEL_CONFIG table).
inline constexpr float kAccelBandwidthHz[8] = {246.0f, 246.0f, 111.4f, 50.4f, 23.9f, 11.5f, 5.7f, 473.0f};
/// Base rates of the sample-rate dividers, Hz (GYRO_SMPLRT_DIV and ACCEL_SMPLRT_DIV_1/2 descriptions).
inline constexpr float kGyroBaseRateHz = 1100.0f;
inline constexpr float kAccelBaseRateHz = 1125.0f;
inline constexpr int kMaxGyroDiv = 255;
inline constexpr int kMaxAccelDiv = 4095;
/// Wait after DEVICE_RESET, us (start-up time of the gyroscope, ~35 ms typical; 100 ms is safe).
inline constexpr int64_t kResetWaitUs = 100000;

}  // namespace kinema::icm20948
