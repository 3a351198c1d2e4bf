#include "drivers/bmp280/bmp280_compensation.hpp"

namespace kinema::bmp280 {

namespace {
uint16_t u16le(const uint8_t* p) { return static_cast<uint16_t>(p[1] << 8 | p[0]); }
int16_t s16le(const uint8_t* p) { return static_cast<int16_t>(u16le(p)); }
// The datasheet's code shifts signed values left; in C++17 that is undefined
// for negative values, so the same scaling is written as a multiplication.
constexpr int64_t pow2(int n) { return int64_t{1} << n; }
}  // namespace

Calibration parse_calibration(const uint8_t* b) {
  Calibration c;
  c.dig_t1 = u16le(b + 0);
  c.dig_t2 = s16le(b + 2);
  c.dig_t3 = s16le(b + 4);
  c.dig_p1 = u16le(b + 6);
  c.dig_p2 = s16le(b + 8);
  c.dig_p3 = s16le(b + 10);
  c.dig_p4 = s16le(b + 12);
  c.dig_p5 = s16le(b + 14);
  c.dig_p6 = s16le(b + 16);
  c.dig_p7 = s16le(b + 18);
  c.dig_p8 = s16le(b + 20);
  c.dig_p9 = s16le(b + 22);
  return c;
}

int32_t compensate_temperature(const Calibration& c, int32_t adc_t, int32_t& t_fine) {
  const int32_t t1 = c.dig_t1;
  const int32_t var1 = (((adc_t >> 3) - t1 * 2) * static_cast<int32_t>(c.dig_t2)) >> 11;
  const int32_t d = (adc_t >> 4) - t1;
  const int32_t var2 = (((d * d) >> 12) * static_cast<int32_t>(c.dig_t3)) >> 14;
  t_fine = var1 + var2;
  return (t_fine * 5 + 128) >> 8;
}

uint32_t compensate_pressure_q24_8(const Calibration& c, int32_t adc_p, int32_t t_fine) {
  int64_t var1 = static_cast<int64_t>(t_fine) - 128000;
  int64_t var2 = var1 * var1 * c.dig_p6;
  var2 = var2 + var1 * c.dig_p5 * pow2(17);
  var2 = var2 + static_cast<int64_t>(c.dig_p4) * pow2(35);
  var1 = ((var1 * var1 * c.dig_p3) >> 8) + var1 * c.dig_p2 * pow2(12);
  var1 = ((pow2(47) + var1) * static_cast<int64_t>(c.dig_p1)) >> 33;
  if (var1 == 0) return 0;  // avoids a division by zero (§3.11.3)
  int64_t p = 1048576 - adc_p;
  p = ((p * pow2(31) - var2) * 3125) / var1;
  var1 = (static_cast<int64_t>(c.dig_p9) * (p >> 13) * (p >> 13)) >> 25;
  var2 = (static_cast<int64_t>(c.dig_p8) * p) >> 19;
  p = ((p + var1 + var2) >> 8) + static_cast<int64_t>(c.dig_p7) * pow2(4);
  return static_cast<uint32_t>(p);
}

}  // namespace kinema::bmp280
