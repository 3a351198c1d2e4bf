// kinema — BMP388 / BMP390 register driver: chip id, soft reset (CMD), the
// calibration coefficients, normal mode at the nearest output rate with the
// largest pressure oversampling whose measurement fits the period, and burst
// reads of pressure + temperature with the datasheet compensation.
#pragma once
#include <string>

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
  float temperature_c() const { return temperature_c_; }

  static int chip_id(i2c::I2cBus& bus, uint8_t address);

 private:
  i2c::RegisterDevice dev_;
  source::Clock& clock_;
  Calibration calib_{};
  const char* name_ = "BMP388";
  float rate_hz_ = 0.0f;
  float temperature_c_ = 0.0f;
};

}  // namespace kinema::bmp388
