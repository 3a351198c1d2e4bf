#include "drivers/mpu9250/mpu9250.hpp"

#include "drivers/mpu6050/mpu6050_registers.hpp"
#include "drivers/mpu9250/mpu9250_registers.hpp"

namespace kinema::mpu9250 {

namespace {
const mpu6050::Mpu6050::Variant& variant() {
  static const mpu6050::Mpu6050::Variant v{"MPU-9250", kWhoAmIValue, kWhoAmIValue9255, kFifoBytes, kDlpfGyroBandwidthHz};
  return v;
}
}  // namespace

Mpu9250::Mpu9250(i2c::I2cBus& bus, uint8_t address, source::Clock& clock)
    : Mpu6050(bus, address, clock, variant()), mag_(bus, clock) {
  // The AK8963 answers on the host bus only with the bypass on (RM register 55).
  int_pin_cfg_ = mpu6050::bits::kI2cBypassEn;
}

bool Mpu9250::configure_more(const source::ImuChipConfig& config, size_t dlpf_cfg, std::string& error) {
  // A_DLPF_CFG with ACCEL_FCHOICE_B = 0: same index as the gyroscope's DLPF_CFG
  // gives a bandwidth within 10 % of it (kDlpfAccelBandwidthHz).
  if (!write_checked(reg::kAccelConfig2, static_cast<uint8_t>(dlpf_cfg), error)) return false;
  mag_on_ = false;
  if (!config.mag) return true;
  if (!mag_.init(error)) return false;
  mag_on_ = true;
  return true;
}

bool Mpu9250::after_read(std::vector<ImuSample>& out, size_t first, std::string& error) {
  if (!mag_on_ || out.size() == first) return true;
  Vec3 m;
  const source::ChipStatus st = mag_.read(m, error);
  if (st == source::ChipStatus::kIoError) return false;
  if (st == source::ChipStatus::kOk) {
    out.back().has_mag = true;
    out.back().mag_ut = m;
  }
  error.clear();  // a magnetic overflow only drops that reading
  return true;
}

}  // namespace kinema::mpu9250
