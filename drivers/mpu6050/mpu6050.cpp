#include "drivers/mpu6050/mpu6050.hpp"

#include <cmath>

#include "drivers/mpu6050/mpu6050_registers.hpp"

namespace kinema::mpu6050 {

namespace {
constexpr int kMaxSmplrtDiv = 255;
const Mpu6050::Variant* mpu6050_variant() {
  static const Mpu6050::Variant v{"MPU-6050", kWhoAmIValue, kWhoAmIValue, kFifoBytes, kDlpfGyroBandwidthHz};
  return &v;
}
}  // namespace

Mpu6050::Mpu6050(i2c::I2cBus& bus, uint8_t address, source::Clock& clock)
    : Mpu6050(bus, address, clock, *mpu6050_variant()) {}

Mpu6050::Mpu6050(i2c::I2cBus& bus, uint8_t address, source::Clock& clock, const Variant& variant)
    : dev_(bus, address), clock_(clock), variant_(variant) {}

int Mpu6050::who_am_i(i2c::I2cBus& bus, uint8_t address) {
  i2c::RegisterDevice dev(bus, address);
  uint8_t v = 0;
  return dev.read_u8(reg::kWhoAmI, v) == 0 ? v : -1;
}

bool Mpu6050::bus_error(int rc, const char* what, std::string& error) {
  if (rc == 0) return false;
  error = dev_.name() + ": " + what + ": " + i2c::describe_errno(rc);
  return true;
}

bool Mpu6050::write_checked(uint8_t reg, uint8_t value, std::string& error) {
  if (bus_error(dev_.write_u8(reg, value), "register write", error)) return false;
  uint8_t back = 0;
  if (bus_error(dev_.read_u8(reg, back), "register read-back", error)) return false;
  if (back != value) {
    error = dev_.name() + ": register 0x" + std::to_string(reg) + " reads back " + std::to_string(back) +
            " after writing " + std::to_string(value);
    return false;
  }
  return true;
}

bool Mpu6050::init(const source::ImuChipConfig& config, std::string& error) {
  uint8_t id = 0;
  if (bus_error(dev_.read_u8(reg::kWhoAmI, id), "WHO_AM_I", error)) return false;
  if (id != variant_.who_am_i && id != variant_.who_am_i_alt) {
    error = dev_.name() + ": WHO_AM_I is " + std::to_string(id) + ", not the " + variant_.name + "'s " +
            std::to_string(variant_.who_am_i);
    return false;
  }
  // Reset sequence of RM §4.26 note: DEVICE_RESET, wait, reset the signal
  // paths, wait; then wake with the PLL clock.
  if (bus_error(dev_.write_u8(reg::kPwrMgmt1, bits::kDeviceReset), "reset", error)) return false;
  clock_.sleep_us(kResetWaitUs);
  if (bus_error(dev_.write_u8(reg::kSignalPathReset, bits::kResetAllSignalPaths), "signal path reset", error)) {
    return false;
  }
  clock_.sleep_us(kResetWaitUs);
  if (!write_checked(reg::kPwrMgmt1, bits::kClkselPllXGyro, error)) return false;

  const size_t dlpf = invensense::pick_bandwidth(
      variant_.gyro_bandwidth_hz, 1, 6, config.bandwidth_hz > 0.0f ? config.bandwidth_hz : 0.5f * config.rate_hz);
  const double div_f = std::lround(kInternalRateHz / (config.rate_hz > 0.0f ? config.rate_hz : 1.0f)) - 1;
  const int div = div_f < 0 ? 0 : (div_f > kMaxSmplrtDiv ? kMaxSmplrtDiv : static_cast<int>(div_f));
  rate_hz_ = kInternalRateHz / static_cast<float>(1 + div);
  const size_t afs = invensense::pick_range(kAccelRangesG, 4, config.accel_range_g);
  const size_t fs = invensense::pick_range(kGyroRangesDps, 4, config.gyro_range_dps);
  scale_ = invensense::scale_for(kAccelRangesG[afs], kGyroRangesDps[fs]);
  if (!write_checked(reg::kConfig, static_cast<uint8_t>(dlpf), error) ||
      !write_checked(reg::kSmplrtDiv, static_cast<uint8_t>(div), error) ||
      !write_checked(reg::kGyroConfig, static_cast<uint8_t>(fs << bits::kFullScaleShift), error) ||
      !write_checked(reg::kAccelConfig, static_cast<uint8_t>(afs << bits::kFullScaleShift), error) ||
      !write_checked(reg::kIntPinCfg, int_pin_cfg_, error) ||
      !configure_more(config, dlpf, error) ||
      !write_checked(reg::kIntEnable, bits::kDataRdyInt | bits::kFifoOflowInt, error) ||
      !write_checked(reg::kFifoEn, bits::kFifoAccelGyro, error)) {
    return false;
  }
  return reset_fifo(error);
}

bool Mpu6050::reset_fifo(std::string& error) {
  // FIFO_RESET works while the FIFO is disabled (RM §4.27); the bit clears itself.
  if (bus_error(dev_.write_u8(reg::kUserCtrl, bits::kUserFifoReset), "FIFO reset", error)) return false;
  if (bus_error(dev_.write_u8(reg::kUserCtrl, bits::kUserFifoEn), "FIFO enable", error)) return false;
  uint8_t status = 0;  // clear a stale overflow flag
  return !bus_error(dev_.read_u8(reg::kIntStatus, status), "INT_STATUS", error);
}

source::ChipStatus Mpu6050::read_fifo(std::vector<ImuSample>& out, std::string& error) {
  uint8_t status = 0;
  if (bus_error(dev_.read_u8(reg::kIntStatus, status), "INT_STATUS", error)) return source::ChipStatus::kIoError;
  source::ChipStatus st = source::ChipStatus::kOverflow;
  if (status & bits::kFifoOflowInt) {
    error = dev_.name() + ": FIFO overflow (INT_STATUS.FIFO_OFLOW_INT)";
  } else {
    const size_t first = out.size();
    const invensense::FifoRegisters regs{reg::kFifoCountH, 0xFF, reg::kFifoRW, variant_.fifo_bytes};
    st = invensense::read_frames(dev_, regs, scale_, out, error);
    if (st == source::ChipStatus::kOk) {
      if (!after_read(out, first, error)) return source::ChipStatus::kIoError;
      return st;
    }
    if (st == source::ChipStatus::kIoError) return st;
  }
  std::string reset_error;
  if (!reset_fifo(reset_error)) {
    error += "; " + reset_error;
    return source::ChipStatus::kIoError;
  }
  return st;
}

}  // namespace kinema::mpu6050
