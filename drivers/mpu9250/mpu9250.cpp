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
    : Mpu6050(bus, address, clock, variant()), bus_(bus), mag_(bus, clock) {
  // The AK8963 answers on the host bus only with the bypass on (RM register 55).
  int_pin_cfg_ = mpu6050::bits::kI2cBypassEn;
}

bool Mpu9250::configure_more(const source::ImuChipConfig& config, size_t dlpf_cfg, std::string& error) {
  // A_DLPF_CFG with ACCEL_FCHOICE_B = 0: same index as the gyroscope's DLPF_CFG
  // gives a bandwidth within 10 % of it (kDlpfAccelBandwidthHz).
  if (!write_checked(reg::kAccelConfig2, static_cast<uint8_t>(dlpf_cfg), error)) return false;
  mag_on_ = mag_silent_ = in_overflow_ = false;
  if (!config.mag) return true;
  std::string mag_error;
  if (!mag_.init(mag_error)) {
    // No answer or another chip at 0x0C: the IMU goes on without it. A bus
    // that fails outright fails the init.
    if (bus_.last_error() != 0 && !i2c::is_absent_error(bus_.last_error())) {
      error = mag_error;
      return false;
    }
    notice(source::SourceError::kIoError, mag_error + "; magnetometer off, accelerometer and gyroscope go on");
    return true;
  }
  mag_on_ = true;
  return true;
}

void Mpu9250::notice(source::SourceError code, std::string message) {
  notices_.push_back(source::ChipNotice{code, std::move(message)});
}

void Mpu9250::take_notices(std::vector<source::ChipNotice>& out) {
  for (source::ChipNotice& n : notices_) out.push_back(std::move(n));
  notices_.clear();
}

bool Mpu9250::after_read(std::vector<ImuSample>& out, size_t first, std::string& error) {
  if (!mag_on_ || out.size() == first) return true;
  Vec3 m;
  std::string mag_error;
  const source::ChipStatus st = mag_.read(m, mag_error);
  if (st == source::ChipStatus::kIoError) {
    if (!i2c::is_absent_error(bus_.last_error())) {
      error = mag_error;
      return false;  // the bus itself failed
    }
    if (!mag_silent_) {
      notice(source::SourceError::kIoError,
             mag_error + "; AK8963 stopped answering: magnetometer readings dropped, accelerometer and gyroscope go on");
    }
    mag_silent_ = true;
    return true;
  }
  mag_silent_ = false;
  if (st == source::ChipStatus::kBadData) {
    // A magnetic overflow drops only that reading; reported once while it lasts.
    if (!in_overflow_) notice(source::SourceError::kBadData, mag_error + "; its readings are dropped while it lasts");
    in_overflow_ = true;
    return true;
  }
  if (st == source::ChipStatus::kOk) {
    in_overflow_ = false;
    out.back().has_mag = true;
    out.back().mag_ut = m;
  }
  return true;
}

}  // namespace kinema::mpu9250
