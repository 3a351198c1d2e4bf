#include "drivers/bmp280/bmp280.hpp"

#include "drivers/bmp280/bmp280_registers.hpp"

namespace kinema::bmp280 {

namespace {
constexpr float kPaPerHpa = 100.0f;
constexpr float kQ24_8 = 256.0f;
constexpr float kCentiDegrees = 100.0f;
constexpr int kMaxNvmWaits = 10;
constexpr double kUsPerS = 1e6;
int32_t adc20(const uint8_t* p) { return static_cast<int32_t>(p[0]) << 12 | p[1] << 4 | p[2] >> 4; }
}  // namespace

Bmp280::Bmp280(i2c::I2cBus& bus, uint8_t address, source::Clock& clock) : dev_(bus, address), clock_(clock) {}

int Bmp280::chip_id(i2c::I2cBus& bus, uint8_t address) {
  i2c::RegisterDevice dev(bus, address);
  uint8_t v = 0;
  return dev.read_u8(reg::kId, v) == 0 ? v : -1;
}

bool Bmp280::init(float rate_hz, std::string& error) {
  const auto fail = [&](int rc, const char* what) {
    error = dev_.name() + ": " + what + ": " + i2c::describe_errno(rc);
    return false;
  };
  uint8_t id = 0;
  int rc = dev_.read_u8(reg::kId, id);
  if (rc != 0) return fail(rc, "chip id");
  if (id != kChipIdBmp280 && id != kChipIdBme280) {
    error = dev_.name() + ": chip id is " + std::to_string(id) + ", not a BMP280 (0x58) or BME280 (0x60)";
    return false;
  }
  name_ = id == kChipIdBmp280 ? "BMP280" : "BME280";
  if ((rc = dev_.write_u8(reg::kReset, kSoftResetWord)) != 0) return fail(rc, "soft reset");
  clock_.sleep_us(kStartupUs);
  // The trimming parameters are copied from NVM after reset; im_update is 1
  // while that runs (§4.3.4).
  uint8_t status = bits::kStatusImUpdate;
  for (int i = 0; i < kMaxNvmWaits && (status & bits::kStatusImUpdate); ++i) {
    if ((rc = dev_.read_u8(reg::kStatus, status)) != 0) return fail(rc, "status");
    if (status & bits::kStatusImUpdate) clock_.sleep_us(kStartupUs);
  }
  if (status & bits::kStatusImUpdate) {
    error = dev_.name() + ": NVM copy did not finish (status.im_update stuck)";
    return false;
  }
  uint8_t cal[kCalibBytes];
  if ((rc = dev_.read(reg::kCalib00, cal, sizeof cal)) != 0) return fail(rc, "calibration");
  calib_ = parse_calibration(cal);
  if (calib_.dig_t1 == 0 || calib_.dig_p1 == 0) {
    error = dev_.name() + ": calibration reads as zero (dig_T1/dig_P1)";
    return false;
  }
  // Normal mode: output period = measurement + standby (§3.6.3); the longest
  // standby that still meets the requested rate.
  const int64_t period_us = rate_hz > 0.0f ? static_cast<int64_t>(kUsPerS / rate_hz) : kMeasureTypicalUs;
  int tsb = 0;
  for (int i = 0; i < 8; ++i) {
    if (kMeasureTypicalUs + kStandbyUs[i] <= period_us) tsb = i;
  }
  rate_hz_ = static_cast<float>(kUsPerS / static_cast<double>(kMeasureTypicalUs + kStandbyUs[tsb]));
  // config is written first: writes to it in normal mode may be ignored (§4.3.6).
  const uint8_t config = static_cast<uint8_t>(tsb << bits::kTsbShift | kFilter16 << bits::kFilterShift);
  const uint8_t ctrl = static_cast<uint8_t>(kOsrsT2 << bits::kOsrsTShift | kOsrsP16 << bits::kOsrsPShift |
                                            bits::kModeNormal);
  if ((rc = dev_.write_u8(reg::kConfig, config)) != 0) return fail(rc, "config");
  if ((rc = dev_.write_u8(reg::kCtrlMeas, ctrl)) != 0) return fail(rc, "ctrl_meas");
  uint8_t back = 0;
  if ((rc = dev_.read_u8(reg::kCtrlMeas, back)) != 0) return fail(rc, "ctrl_meas read-back");
  if (back != ctrl) {
    error = dev_.name() + ": ctrl_meas reads back " + std::to_string(back) + " after writing " + std::to_string(ctrl);
    return false;
  }
  return true;
}

source::ChipStatus Bmp280::read(float& pressure_hpa, std::string& error) {
  uint8_t d[kDataBytes];
  // One burst over pressure and temperature: the chip's shadowing keeps the
  // pair from one measurement (§3.10).
  const int rc = dev_.read(reg::kPressMsb, d, sizeof d);
  if (rc != 0) {
    error = dev_.name() + ": data: " + i2c::describe_errno(rc);
    return source::ChipStatus::kIoError;
  }
  const int32_t adc_p = adc20(d), adc_t = adc20(d + 3);
  if (adc_p == kAdcSkipped || adc_t == kAdcSkipped) return source::ChipStatus::kNotReady;
  int32_t t_fine = 0;
  temperature_c_ = static_cast<float>(compensate_temperature(calib_, adc_t, t_fine)) / kCentiDegrees;
  const uint32_t p = compensate_pressure_q24_8(calib_, adc_p, t_fine);
  if (p == 0) {
    error = dev_.name() + ": pressure compensation failed (calibration)";
    return source::ChipStatus::kBadData;
  }
  pressure_hpa = static_cast<float>(p) / kQ24_8 / kPaPerHpa;
  return source::ChipStatus::kOk;
}

}  // namespace kinema::bmp280
