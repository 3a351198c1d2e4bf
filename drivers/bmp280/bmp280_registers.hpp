// kinema — BMP280 register map: Bosch Sensortec "BMP280 Digital Pressure
// Sensor" datasheet BST-BMP280-DS001 rev 1.14 (2015), §4.2 (memory map) and
// §4.3 (register descriptions). The BME280 (BST-BME280-DS002) has the same
// pressure and temperature registers, calibration and compensation.
#pragma once
#include <cstdint>

namespace kinema::bmp280 {

/// 7-bit I2C address with SDO low / high (§5.2).
inline constexpr uint8_t kAddressSdoLow = 0x76;
inline constexpr uint8_t kAddressSdoHigh = 0x77;

namespace reg {
inline constexpr uint8_t kCalib00 = 0x88;   ///< §4.3.1 / table 17: dig_T1..dig_P9, 0x88..0x9F, LE
inline constexpr uint8_t kId = 0xD0;        ///< §4.3.2
inline constexpr uint8_t kReset = 0xE0;     ///< §4.3.3
inline constexpr uint8_t kStatus = 0xF3;    ///< §4.3.4: measuring [3], im_update [0]
inline constexpr uint8_t kCtrlMeas = 0xF4;  ///< §4.3.5: osrs_t [7:5], osrs_p [4:2], mode [1:0]
inline constexpr uint8_t kConfig = 0xF5;    ///< §4.3.6: t_sb [7:5], filter [4:2]
inline constexpr uint8_t kPressMsb = 0xF7;  ///< §4.3.7: press_msb, lsb, xlsb [7:4]; then temp 0xFA..0xFC
}  // namespace reg

inline constexpr uint8_t kChipIdBmp280 = 0x58;
inline constexpr uint8_t kChipIdBme280 = 0x60;
inline constexpr uint8_t kSoftResetWord = 0xB6;  ///< §4.3.3
inline constexpr int kCalibBytes = 24;
inline constexpr int kDataBytes = 6;
/// press/temp read 0x80000 until a first measurement (reset values 0x80, 0x00, 0x00, §4.2).
inline constexpr int32_t kAdcSkipped = 0x80000;

namespace bits {
inline constexpr uint8_t kStatusImUpdate = 0x01;
inline constexpr uint8_t kModeNormal = 0x03;
inline constexpr int kOsrsTShift = 5;
inline constexpr int kOsrsPShift = 2;
inline constexpr int kTsbShift = 5;
inline constexpr int kFilterShift = 2;
}  // namespace bits

/// Settings of the "indoor navigation" use case (§3.4, table 7): normal
/// mode, pressure x16, temperature x2, IIR coefficient 16.
inline constexpr uint8_t kOsrsP16 = 0x05;
inline constexpr uint8_t kOsrsT2 = 0x02;
inline constexpr uint8_t kFilter16 = 0x04;
/// Typical measurement time with x16 / x2, us (§3.8.1 table 13: 37.8 ms).
inline constexpr int64_t kMeasureTypicalUs = 37800;
/// Standby times by t_sb 0..7, us (§3.6.3 table 11).
inline constexpr int64_t kStandbyUs[8] = {500, 62500, 125000, 250000, 500000, 1000000, 2000000, 4000000};
/// Start-up after power-on or soft reset, us (§1 table 2: 2 ms).
inline constexpr int64_t kStartupUs = 2000;

}  // namespace kinema::bmp280
