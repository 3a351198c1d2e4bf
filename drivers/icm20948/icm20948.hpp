// kinema — ICM-20948 register driver (accelerometer + gyroscope through the
// FIFO; its AK09916 magnetometer sits behind the chip's own I2C master and is
// not read here). Registers live in banks: every access selects its bank
// first, remembering the current one so that a burst of bank-0 reads costs
// no extra writes.
#pragma once
#include <string>
#include <vector>

#include "drivers/i2c/i2c_bus.hpp"
#include "drivers/icm20948/icm20948_registers.hpp"
#include "drivers/invensense/invensense_fifo.hpp"
#include "drivers/source/chip.hpp"
#include "drivers/source/clock.hpp"

namespace kinema::icm20948 {

class Icm20948 final : public source::ImuChip {
 public:
  Icm20948(i2c::I2cBus& bus, uint8_t address, source::Clock& clock);
  const char* chip_name() const override { return "ICM-20948"; }
  bool init(const source::ImuChipConfig& config, std::string& error) override;
  float rate_hz() const override { return rate_hz_; }
  source::ChipStatus read_fifo(std::vector<ImuSample>& out, std::string& error) override;
  size_t fifo_capacity_samples() const override { return kFifoBytes / invensense::kFrameBytes; }

  /// WHO_AM_I (bank 0, 0x00) at `address`, or -1 when nothing answers.
  static int who_am_i(i2c::I2cBus& bus, uint8_t address);

 private:
  int select(uint8_t bank);
  int read(Register r, uint8_t* out, size_t n);
  int write(Register r, uint8_t value);
  bool write_checked(Register r, uint8_t value, std::string& error);
  bool reset_fifo(std::string& error);
  std::string fail(int rc, const char* what);

  i2c::RegisterDevice dev_;
  source::Clock& clock_;
  int bank_ = -1;  ///< bank selected in the chip, -1 = unknown
  invensense::FifoScale scale_{};
  float rate_hz_ = 0.0f;
};

}  // namespace kinema::icm20948
