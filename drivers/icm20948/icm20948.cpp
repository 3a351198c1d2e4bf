#include "drivers/icm20948/icm20948.hpp"

#include <cmath>

namespace kinema::icm20948 {

namespace {
int clamp_div(double div, int max_div) {
  return div < 0 ? 0 : (div > max_div ? max_div : static_cast<int>(div));
}
}  // namespace

Icm20948::Icm20948(i2c::I2cBus& bus, uint8_t address, source::Clock& clock) : dev_(bus, address), clock_(clock) {}

int Icm20948::who_am_i(i2c::I2cBus& bus, uint8_t address) {
  i2c::RegisterDevice dev(bus, address);
  uint8_t v = 0;
  if (dev.write_u8(kRegBankSel, 0) != 0) return -1;
  return dev.read_u8(reg::kWhoAmI.address, v) == 0 ? v : -1;
}

int Icm20948::select(uint8_t bank) {
  if (bank_ == bank) return 0;
  const int rc = dev_.write_u8(kRegBankSel, static_cast<uint8_t>(bank << kBankShift));
  bank_ = rc == 0 ? bank : -1;
  return rc;
}

int Icm20948::read(Register r, uint8_t* out, size_t n) {
  const int rc = select(r.bank);
  return rc != 0 ? rc : dev_.read(r.address, out, n);
}

int Icm20948::write(Register r, uint8_t value) {
  const int rc = select(r.bank);
  return rc != 0 ? rc : dev_.write_u8(r.address, value);
}

std::string Icm20948::fail(int rc, const char* what) {
  bank_ = -1;  // after a bus error the chip's bank is not known
  return dev_.name() + ": " + what + ": " + i2c::describe_errno(rc);
}

bool Icm20948::write_checked(Register r, uint8_t value, std::string& error) {
  int rc = write(r, value);
  if (rc != 0) {
    error = fail(rc, "register write");
    return false;
  }
  uint8_t back = 0;
  if ((rc = read(r, &back, 1)) != 0) {
    error = fail(rc, "register read-back");
    return false;
  }
  if (back != value) {
    error = dev_.name() + ": bank " + std::to_string(r.bank) + " register " + std::to_string(r.address) +
            " reads back " + std::to_string(back) + " after writing " + std::to_string(value);
    return false;
  }
  return true;
}

bool Icm20948::init(const source::ImuChipConfig& config, std::string& error) {
  bank_ = -1;
  uint8_t id = 0;
  int rc = read(reg::kWhoAmI, &id, 1);
  if (rc != 0) {
    error = fail(rc, "WHO_AM_I");
    return false;
  }
  if (id != kWhoAmIValue) {
    error = dev_.name() + ": WHO_AM_I is " + std::to_string(id) + ", not the ICM-20948's " +
            std::to_string(kWhoAmIValue);
    return false;
  }
  if ((rc = write(reg::kPwrMgmt1, bits::kDeviceReset)) != 0) {
    error = fail(rc, "reset");
    return false;
  }
  clock_.sleep_us(kResetWaitUs);
  bank_ = -1;  // the reset returned REG_BANK_SEL to bank 0, but be explicit
  const float rate = config.rate_hz > 0.0f ? config.rate_hz : 1.0f;
  const float target_bw = config.bandwidth_hz > 0.0f ? config.bandwidth_hz : 0.5f * rate;
  const int gdiv = clamp_div(std::lround(kGyroBaseRateHz / rate) - 1.0, kMaxGyroDiv);
  const int adiv = clamp_div(std::lround(kAccelBaseRateHz / rate) - 1.0, kMaxAccelDiv);
  // The FIFO takes a frame at the gyroscope's rate (its ODR is the faster
  // clock of the two here); the accelerometer's divider is set to the nearest.
  rate_hz_ = kGyroBaseRateHz / static_cast<float>(1 + gdiv);
  const size_t gbw = invensense::pick_bandwidth(kGyroBandwidthHz, 0, 6, target_bw);
  const size_t abw = invensense::pick_bandwidth(kAccelBandwidthHz, 1, 6, target_bw);
  const size_t afs = invensense::pick_range(kAccelRangesG, 4, config.accel_range_g);
  const size_t gfs = invensense::pick_range(kGyroRangesDps, 4, config.gyro_range_dps);
  scale_ = invensense::scale_for(kAccelRangesG[afs], kGyroRangesDps[gfs]);
  const auto field = [](size_t dlpf, size_t fs) {
    return static_cast<uint8_t>(dlpf << bits::kDlpfShift | fs << bits::kFullScaleShift | bits::kFchoice);
  };
  if (!write_checked(reg::kPwrMgmt1, bits::kClkselAuto, error) ||
      !write_checked(reg::kPwrMgmt2, 0, error) ||
      !write_checked(reg::kGyroSmplrtDiv, static_cast<uint8_t>(gdiv), error) ||
      !write_checked(reg::kGyroConfig1, field(gbw, gfs), error) ||
      !write_checked(reg::kAccelSmplrtDiv1, static_cast<uint8_t>((adiv >> 8) & bits::kAccelDivHighMask), error) ||
      !write_checked(reg::kAccelSmplrtDiv2, static_cast<uint8_t>(adiv & 0xFF), error) ||
      !write_checked(reg::kAccelConfig, field(abw, afs), error) ||
      !write_checked(reg::kIntPinCfg, 0, error) ||
      !write_checked(reg::kIntEnable1, bits::kRawDataRdyEn, error) ||
      !write_checked(reg::kIntEnable2, bits::kFifoOverflowAll, error) ||
      !write_checked(reg::kFifoMode, 0, error) ||
      !write_checked(reg::kFifoEn2, bits::kFifoAccelGyro, error)) {
    return false;
  }
  return reset_fifo(error);
}

bool Icm20948::reset_fifo(std::string& error) {
  int rc = write(reg::kFifoRst, bits::kFifoResetAll);
  if (rc == 0) rc = write(reg::kFifoRst, 0);
  if (rc == 0) rc = write(reg::kUserCtrl, bits::kUserFifoEn);
  uint8_t status = 0;  // clear a stale overflow flag
  if (rc == 0) rc = read(reg::kIntStatus2, &status, 1);
  if (rc != 0) {
    error = fail(rc, "FIFO reset");
    return false;
  }
  return true;
}

source::ChipStatus Icm20948::read_fifo(std::vector<ImuSample>& out, std::string& error) {
  uint8_t status = 0;
  int rc = read(reg::kIntStatus2, &status, 1);
  if (rc != 0) {
    error = fail(rc, "INT_STATUS_2");
    return source::ChipStatus::kIoError;
  }
  source::ChipStatus st = source::ChipStatus::kOverflow;
  if (status & bits::kFifoOverflowAll) {
    error = dev_.name() + ": FIFO overflow (INT_STATUS_2.FIFO_OVERFLOW_INT)";
  } else {
    if ((rc = select(0)) != 0) {
      error = fail(rc, "bank select");
      return source::ChipStatus::kIoError;
    }
    const invensense::FifoRegisters regs{reg::kFifoCountH.address, kFifoCountHighMask, reg::kFifoRW.address,
                                         kFifoBytes};
    st = invensense::read_frames(dev_, regs, scale_, out, error);
    if (st == source::ChipStatus::kOk) return st;
    if (st == source::ChipStatus::kIoError) {
      bank_ = -1;
      return st;
    }
  }
  std::string reset_error;
  if (!reset_fifo(reset_error)) {
    error += "; " + reset_error;
    return source::ChipStatus::kIoError;
  }
  return st;
}

}  // namespace kinema::icm20948
