// kinema — MPU-6050 register driver (and the base of the MPU-9250's, which
// keeps the same map): identify by WHO_AM_I, reset, set range, rate and
// digital low-pass, run the FIFO with accelerometer + gyroscope frames, and
// read it in bursts. A FIFO overflow (INT_STATUS.FIFO_OFLOW_INT, cleared on
// read, or a full count) resets the FIFO and drops what was in it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/i2c/i2c_bus.hpp"
#include "drivers/invensense/invensense_fifo.hpp"
#include "drivers/source/chip.hpp"
#include "drivers/source/clock.hpp"

namespace kinema::mpu6050 {

class Mpu6050 : public source::ImuChip {
 public:
  /// What differs between the parts that share this register map.
  struct Variant {
    const char* name;
    uint8_t who_am_i;
    uint8_t who_am_i_alt;  ///< a second accepted value (same as who_am_i when none)
    uint16_t fifo_bytes;
    const float* gyro_bandwidth_hz;  ///< by DLPF_CFG 0..6
  };

  Mpu6050(i2c::I2cBus& bus, uint8_t address, source::Clock& clock);
  const char* chip_name() const override { return variant_.name; }
  bool init(const source::ImuChipConfig& config, std::string& error) override;
  float rate_hz() const override { return rate_hz_; }
  source::ChipStatus read_fifo(std::vector<ImuSample>& out, std::string& error) override;
  size_t fifo_capacity_samples() const override { return variant_.fifo_bytes / invensense::kFrameBytes; }

  /// Reads WHO_AM_I at `address`; its value, or -1 when the chip does not answer.
  static int who_am_i(i2c::I2cBus& bus, uint8_t address);

 protected:
  Mpu6050(i2c::I2cBus& bus, uint8_t address, source::Clock& clock, const Variant& variant);
  /// After the common configuration, before the FIFO starts (MPU-9250:
  /// accelerometer low-pass, magnetometer).
  virtual bool configure_more(const source::ImuChipConfig&, size_t /*dlpf_cfg*/, std::string&) { return true; }
  /// After frames were appended from index `first` (MPU-9250: magnetometer).
  virtual bool after_read(std::vector<ImuSample>&, size_t /*first*/, std::string&) { return true; }
  /// Writes a register and reads it back; false with `error` on a bus error or
  /// a mismatch (a chip that does not keep its configuration).
  bool write_checked(uint8_t reg, uint8_t value, std::string& error);
  bool bus_error(int rc, const char* what, std::string& error);

  i2c::RegisterDevice dev_;
  source::Clock& clock_;
  uint8_t int_pin_cfg_ = 0;  ///< INT_PIN_CFG value (MPU-9250 adds BYPASS_EN)

 private:
  bool reset_fifo(std::string& error);
  Variant variant_;
  invensense::FifoScale scale_{};
  float rate_hz_ = 0.0f;
};

}  // namespace kinema::mpu6050
