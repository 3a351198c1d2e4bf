// kinema — BMP388 compensation: the datasheet's floating-point formulas
// (BST-BMP388-DS001 §9.1: NVM coefficients to PAR_*, §9.2 temperature, §9.3
// pressure). The part has no integer formula in its datasheet.
#pragma once
#include <cstdint>

namespace kinema::bmp388 {

/// The coefficients as stored (§3.11.1 table: 0x31..0x45, little-endian).
struct NvmCalibration {
  uint16_t t1 = 0, t2 = 0;
  int8_t t3 = 0;
  int16_t p1 = 0, p2 = 0;
  int8_t p3 = 0, p4 = 0;
  uint16_t p5 = 0, p6 = 0;
  int8_t p7 = 0, p8 = 0;
  int16_t p9 = 0;
  int8_t p10 = 0, p11 = 0;
};

/// PAR_* of §9.1: the NVM values scaled by their powers of two.
struct Calibration {
  double t1, t2, t3, p1, p2, p3, p4, p5, p6, p7, p8, p9, p10, p11;
};

NvmCalibration parse_calibration(const uint8_t* bytes);
Calibration scale_calibration(const NvmCalibration& nvm);
/// Linearised temperature t_lin, degC (§9.2).
double compensate_temperature(const Calibration& c, uint32_t adc_t);
/// Pressure, Pa (§9.3), from t_lin.
double compensate_pressure(const Calibration& c, uint32_t adc_p, double t_lin);

}  // namespace kinema::bmp388
