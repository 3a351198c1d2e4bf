// kinema — BMP280 compensation, the integer formulas of the datasheet
// (BST-BMP280-DS001 rev 1.14 §3.11.3: temperature in 32-bit, pressure in
// 64-bit fixed point). Checked against the worked example of §3.12 in
// tests/drivers/bmp280_test.cpp.
#pragma once
#include <cstdint>

namespace kinema::bmp280 {

/// Trimming parameters dig_T1..dig_P9 (§3.11.2 table 17), in register order.
struct Calibration {
  uint16_t dig_t1 = 0;
  int16_t dig_t2 = 0, dig_t3 = 0;
  uint16_t dig_p1 = 0;
  int16_t dig_p2 = 0, dig_p3 = 0, dig_p4 = 0, dig_p5 = 0, dig_p6 = 0, dig_p7 = 0, dig_p8 = 0, dig_p9 = 0;
};

/// Parses the 24 bytes read from calib00 (0x88), little-endian words.
Calibration parse_calibration(const uint8_t* bytes);

/// "bmp280_compensate_T_int32": temperature in 0.01 degC; sets t_fine.
int32_t compensate_temperature(const Calibration& c, int32_t adc_t, int32_t& t_fine);
/// "bmp280_compensate_P_int64": pressure in Pa as Q24.8 (divide by 256);
/// 0 when the calibration would divide by zero.
uint32_t compensate_pressure_q24_8(const Calibration& c, int32_t adc_p, int32_t t_fine);

}  // namespace kinema::bmp280
