// kinema — MPU-9250 register driver: the MPU-6050's (same register map) plus
// the separate accelerometer low-pass (ACCEL_CONFIG2), the 512-byte FIFO, and
// the AK8963 magnetometer reached through the I2C bypass. The newest
// magnetometer reading rides on the newest IMU sample of each FIFO read. A
// magnetometer that does not answer (at init or later) is reported once and
// left out; accelerometer and gyroscope go on.
#pragma once
#include "drivers/mpu6050/mpu6050.hpp"
#include "drivers/mpu9250/ak8963.hpp"

namespace kinema::mpu9250 {

class Mpu9250 final : public mpu6050::Mpu6050 {
 public:
  Mpu9250(i2c::I2cBus& bus, uint8_t address, source::Clock& clock);
  bool has_mag() const override { return mag_on_; }
  void take_notices(std::vector<source::ChipNotice>& out) override;

 private:
  bool configure_more(const source::ImuChipConfig& config, size_t dlpf_cfg, std::string& error) override;
  bool after_read(std::vector<ImuSample>& out, size_t first, std::string& error) override;
  void notice(source::SourceError code, std::string message);
  i2c::I2cBus& bus_;
  ak8963::Ak8963 mag_;
  bool mag_on_ = false;
  bool mag_silent_ = false;   ///< its loss was reported
  bool in_overflow_ = false;  ///< a magnetic overflow was reported and goes on
  std::vector<source::ChipNotice> notices_;
};

}  // namespace kinema::mpu9250
