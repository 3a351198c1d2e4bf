// kinema — BMP280 (and BME280) register driver: chip id, soft reset, trimming
// parameters, normal mode with the datasheet's indoor-navigation settings,
// and burst reads of pressure + temperature, compensated with the integer
// formulas (bmp280_compensation.hpp).
#pragma once
#include <string>

#include "drivers/bmp280/bmp280_compensation.hpp"
#include "drivers/i2c/i2c_bus.hpp"
#include "drivers/source/chip.hpp"
#include "drivers/source/clock.hpp"

namespace kinema::bmp280 {

class Bmp280 final : public source::BaroChip {
 public:
  Bmp280(i2c::I2cBus& bus, uint8_t address, source::Clock& clock);
  const char* chip_name() const override { return name_; }
  bool init(float rate_hz, std::string& error) override;
  float rate_hz() const override { return rate_hz_; }
  source::ChipStatus read(float& pressure_hpa, std::string& error) override;
  /// Temperature of the last read, degC.
  float temperature_c() const { return temperature_c_; }

  /// Chip id register (0xD0) at `address`, or -1 when nothing answers.
  static int chip_id(i2c::I2cBus& bus, uint8_t address);

 private:
  i2c::RegisterDevice dev_;
  source::Clock& clock_;
  Calibration calib_;
  const char* name_ = "BMP280";
  float rate_hz_ = 0.0f;
  float temperature_c_ = 0.0f;
};

}  // namespace kinema::bmp280
