#include "drivers/bmp388/bmp388_compensation.hpp"

#include <cmath>

namespace kinema::bmp388 {

namespace {
uint16_t u16le(const uint8_t* p) { return static_cast<uint16_t>(p[1] << 8 | p[0]); }
double p2(int e) { return std::ldexp(1.0, e); }
}  // namespace

NvmCalibration parse_calibration(const uint8_t* b) {
  NvmCalibration n;
  n.t1 = u16le(b + 0);
  n.t2 = u16le(b + 2);
  n.t3 = static_cast<int8_t>(b[4]);
  n.p1 = static_cast<int16_t>(u16le(b + 5));
  n.p2 = static_cast<int16_t>(u16le(b + 7));
  n.p3 = static_cast<int8_t>(b[9]);
  n.p4 = static_cast<int8_t>(b[10]);
  n.p5 = u16le(b + 11);
  n.p6 = u16le(b + 13);
  n.p7 = static_cast<int8_t>(b[15]);
  n.p8 = static_cast<int8_t>(b[16]);
  n.p9 = static_cast<int16_t>(u16le(b + 17));
  n.p10 = static_cast<int8_t>(b[19]);
  n.p11 = static_cast<int8_t>(b[20]);
  return n;
}

Calibration scale_calibration(const NvmCalibration& n) {
  // §9.1: PAR_T1 = NVM_PAR_T1 / 2^-8, PAR_P1 = (NVM_PAR_P1 - 2^14) / 2^20, ...
  constexpr int kP1P2Offset = 14;
  Calibration c{};
  c.t1 = n.t1 / p2(-8);
  c.t2 = n.t2 / p2(30);
  c.t3 = n.t3 / p2(48);
  c.p1 = (n.p1 - p2(kP1P2Offset)) / p2(20);
  c.p2 = (n.p2 - p2(kP1P2Offset)) / p2(29);
  c.p3 = n.p3 / p2(32);
  c.p4 = n.p4 / p2(37);
  c.p5 = n.p5 / p2(-3);
  c.p6 = n.p6 / p2(6);
  c.p7 = n.p7 / p2(8);
  c.p8 = n.p8 / p2(15);
  c.p9 = n.p9 / p2(48);
  c.p10 = n.p10 / p2(48);
  c.p11 = n.p11 / p2(65);
  return c;
}

double compensate_temperature(const Calibration& c, uint32_t adc_t) {
  const double d1 = static_cast<double>(adc_t) - c.t1;
  const double d2 = d1 * c.t2;
  return d2 + d1 * d1 * c.t3;
}

double compensate_pressure(const Calibration& c, uint32_t adc_p, double t) {
  const double up = static_cast<double>(adc_p);
  const double out1 = c.p5 + c.p6 * t + c.p7 * t * t + c.p8 * t * t * t;
  const double out2 = up * (c.p1 + c.p2 * t + c.p3 * t * t + c.p4 * t * t * t);
  const double out3 = up * up * (c.p9 + c.p10 * t) + up * up * up * c.p11;
  return out1 + out2 + out3;
}

}  // namespace kinema::bmp388
