// kinema — BMP388 / BMP390 register driver: chip id, soft reset (CMD), the
// calibration coefficients, normal mode at the nearest output rate with the
// largest pressure oversampling whose measurement fits the period, and the
// datasheet compensation. Measurements go through the FIFO (pressure +
// temperature frames, sensor time, stop on full), read in bursts; the data
// registers remain readable one measurement at a time (read()).
#pragma once
#include <string>
#include <vector>

#include "drivers/bmp388/bmp388_compensation.hpp"
#include "drivers/i2c/i2c_bus.hpp"
#include "drivers/source/chip.hpp"
#include "drivers/source/clock.hpp"

namespace kinema::bmp388 {

class Bmp388 final : public source::BaroChip {
 public:
  Bmp388(i2c::I2cBus& bus, uint8_t address, source::Clock& clock);
  const char* chip_name() const override { return name_; }
  bool init(float rate_hz, std::string& error) override;
  float rate_hz() const override { return rate_hz_; }
  source::ChipStatus read(float& pressure_hpa, std::string& error) override;
  bool has_fifo() const override { return true; }
  source::ChipStatus read_fifo(std::vector<float>& pressures_hpa, std::string& error) override;
  size_t fifo_capacity_samples() const override;
  float temperature_c() const { return temperature_c_; }
  /// The sensor time of the latest sensor-time frame (SENSORTIME, 24 bit).
  uint32_t sensor_time() const { return sensor_time_; }
  /// Config-change frames seen in the FIFO (the configuration was rewritten).
  uint64_t config_changes() const { return config_changes_; }

  static int chip_id(i2c::I2cBus& bus, uint8_t address);

 private:
  i2c::RegisterDevice dev_;
  source::Clock& clock_;
  Calibration calib_{};
  const char* name_ = "BMP388";
  float rate_hz_ = 0.0f;
  float temperature_c_ = 0.0f;
  uint32_t sensor_time_ = 0;
  uint64_t config_changes_ = 0;
  std::vector<uint8_t> buf_;  ///< one FIFO burst

  bool flush_fifo(std::string& error);
  /// The compensated pressure of a temperature + pressure payload, hPa.
  float convert(uint32_t adc_p, uint32_t adc_t);
  /// Frames of buf_ into `out`; kBadData at the first frame that cannot be right.
  source::ChipStatus parse_fifo(std::vector<float>& out, std::string& error);
};

}  // namespace kinema::bmp388
