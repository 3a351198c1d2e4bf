#include "drivers/icm20948/icm20948.hpp"

#include <cmath>

namespace kinema::icm20948 {

namespace {
int clamp_div(double div, int max_div) {
  return div < 0 ? 0 : (div > max_div ? max_div : static_cast<int>(div));
}
int16_t le16(const uint8_t* p) { return static_cast<int16_t>(static_cast<uint16_t>(p[1] << 8 | p[0])); }
/// An I2C_SLV4 transaction runs at the next sample tick: it is polled for
/// every half sample period, for at most this many polls (four periods).
constexpr int kSlv4Polls = 8;
constexpr float kUsPerS = 1e6f;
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
      !write_checked(reg::kFifoMode, 0, error)) {
    return false;
  }
  mag_on_ = false;
  nack_before_ = mag_silent_ = in_overflow_ = false;
  if (config.mag) {
    std::string mag_error;
    const MagInit m = init_mag(mag_error);
    if (m == MagInit::kBusError) {
      error = mag_error;
      return false;
    }
    if (m == MagInit::kAbsent) {
      // The IMU is fine without it: the master is switched off again below
      // (USER_CTRL) and the fault reported.
      notice(source::SourceError::kIoError, mag_error + "; magnetometer off, accelerometer and gyroscope go on");
      int rc = write(reg::kI2cSlv0Ctrl, 0);
      if (rc != 0) {
        error = fail(rc, "I2C_SLV0_CTRL");
        return false;
      }
    }
    mag_on_ = m == MagInit::kOk;
  }
  if (!write_checked(reg::kFifoEn1, mag_on_ ? bits::kSlv0FifoEn : 0, error) ||
      !write_checked(reg::kFifoEn2, bits::kFifoAccelGyro, error)) {
    return false;
  }
  return reset_fifo(error);
}

void Icm20948::notice(source::SourceError code, std::string message) {
  notices_.push_back(source::ChipNotice{code, std::move(message)});
}

void Icm20948::take_notices(std::vector<source::ChipNotice>& out) {
  for (source::ChipNotice& n : notices_) out.push_back(std::move(n));
  notices_.clear();
}

bool Icm20948::slv4_transfer(uint8_t ak_reg, bool is_read, uint8_t& value, bool& absent, std::string& error) {
  absent = false;
  int rc = write(reg::kI2cSlv4Addr, static_cast<uint8_t>(ak09916::kAddress | (is_read ? bits::kI2cSlvRnw : 0)));
  if (rc == 0) rc = write(reg::kI2cSlv4Reg, ak_reg);
  if (rc == 0 && !is_read) rc = write(reg::kI2cSlv4Do, value);
  if (rc == 0) rc = write(reg::kI2cSlv4Ctrl, bits::kI2cSlvEn);
  if (rc != 0) {
    error = fail(rc, "I2C_SLV4 set-up");
    return false;
  }
  const int64_t poll_us = static_cast<int64_t>(kUsPerS / rate_hz_) / 2;
  for (int i = 0; i < kSlv4Polls; ++i) {
    clock_.sleep_us(poll_us);
    uint8_t status = 0;
    if ((rc = read(reg::kI2cMstStatus, &status, 1)) != 0) {
      error = fail(rc, "I2C_MST_STATUS");
      return false;
    }
    if (status & bits::kI2cSlv4Nack) {
      absent = true;
      error = dev_.name() + ": AK09916 (0x0C on the auxiliary bus) does not answer (I2C_MST_STATUS.I2C_SLV4_NACK)";
      return false;
    }
    if (status & bits::kI2cSlv4Done) {
      if (is_read && (rc = read(reg::kI2cSlv4Di, &value, 1)) != 0) {
        error = fail(rc, "I2C_SLV4_DI");
        return false;
      }
      return true;
    }
  }
  absent = true;
  error = dev_.name() + ": the I2C master never finished an AK09916 transaction (no I2C_SLV4_DONE)";
  return false;
}

Icm20948::MagInit Icm20948::init_mag(std::string& error) {
  // The master on, stop between reads, ~400 kHz (bank 3 I2C_MST_CTRL).
  if (!write_checked(reg::kUserCtrl, bits::kUserI2cMstEn, error) ||
      !write_checked(reg::kI2cMstCtrl, bits::kI2cMstPNsr | bits::kI2cMstClk400k, error) ||
      !write_checked(reg::kI2cSlv0Ctrl, 0, error)) {
    return MagInit::kBusError;
  }
  bool absent = false;
  const auto step = [&](uint8_t ak_reg, bool is_read, uint8_t& value) {
    return slv4_transfer(ak_reg, is_read, value, absent, error);
  };
  uint8_t v = ak09916::bits::kCntl3Srst;
  if (!step(ak09916::reg::kCntl3, false, v)) return absent ? MagInit::kAbsent : MagInit::kBusError;
  clock_.sleep_us(ak09916::kResetWaitUs);
  if (!step(ak09916::reg::kWia2, true, v)) return absent ? MagInit::kAbsent : MagInit::kBusError;
  if (v != ak09916::kWia2Value) {
    error = dev_.name() + ": AK09916 WIA2 is " + std::to_string(v) + ", not " + std::to_string(ak09916::kWia2Value);
    return MagInit::kAbsent;
  }
  // The fastest continuous mode not above the IMU's rate (each reading then
  // lands in a frame of its own), the slowest when the IMU is slower still.
  const ak09916::ContinuousMode* mode = &ak09916::kContinuousModes[3];
  for (const ak09916::ContinuousMode& m : ak09916::kContinuousModes) {
    if (m.rate_hz <= rate_hz_) {
      mode = &m;
      break;
    }
  }
  v = mode->mode;
  if (!step(ak09916::reg::kCntl2, false, v)) return absent ? MagInit::kAbsent : MagInit::kBusError;
  mag_rate_hz_ = mode->rate_hz;
  // SLV0 reads ST1..ST2 at every sample into EXT_SLV_SENS_DATA_00.. (and, with
  // FIFO_EN_1.SLV_0_FIFO_EN, into the FIFO frame).
  if (!write_checked(reg::kI2cSlv0Addr, bits::kI2cSlvRnw | ak09916::kAddress, error) ||
      !write_checked(reg::kI2cSlv0Reg, ak09916::reg::kSt1, error) ||
      !write_checked(reg::kI2cSlv0Ctrl, bits::kI2cSlvEn | ak09916::kReadLength, error)) {
    return MagInit::kBusError;
  }
  return MagInit::kOk;
}

void Icm20948::decode_mag(std::vector<ImuSample>& out, size_t first, uint8_t mst_status) {
  // After a NACK EXT_SLV_SENS_DATA keeps its old bytes, so the frames would
  // repeat a stale reading. The flag read now covers the frames of this
  // batch; a frame written between the previous FIFO read and the previous
  // status read is in this batch too, so a NACK then drops this batch as well.
  const bool nack = nack_before_ || (mst_status & bits::kI2cSlv0Nack);
  nack_before_ = (mst_status & bits::kI2cSlv0Nack) != 0;
  if (nack) {
    if (!mag_silent_) {
      notice(source::SourceError::kIoError,
             dev_.name() + ": AK09916 stopped answering (I2C_MST_STATUS.I2C_SLV0_NACK); magnetometer readings "
                           "dropped, accelerometer and gyroscope go on");
    }
    mag_silent_ = true;
    return;
  }
  for (size_t i = first; i < out.size(); ++i) {
    const uint8_t* m = ext_.data() + (i - first) * ak09916::kReadLength;
    // No DRDY: the master read the previous measurement again. DOR (a
    // measurement skipped) leaves this one valid.
    if (!(m[ak09916::kSt1Offset] & ak09916::bits::kSt1Drdy)) continue;
    if (m[ak09916::kSt2Offset] & ak09916::bits::kSt2Hofl) {
      ++mag_overflows_;
      if (!in_overflow_) {
        notice(source::SourceError::kBadData,
               dev_.name() + ": AK09916 magnetic sensor overflow (ST2.HOFL); its readings are dropped while it lasts");
      }
      in_overflow_ = true;
      continue;
    }
    in_overflow_ = false;
    mag_silent_ = false;  // answering again: a later loss is reported anew
    const uint8_t* d = m + ak09916::kDataOffset;
    const Vec3 raw(le16(d), le16(d + 2), le16(d + 4));
    out[i].has_mag = true;
    out[i].mag_ut = Vec3(raw.x, -raw.y, -raw.z) * ak09916::kUtPerLsb;  // DS-000189 §12: y, z reversed
  }
}

bool Icm20948::reset_fifo(std::string& error) {
  int rc = write(reg::kFifoRst, bits::kFifoResetAll);
  if (rc == 0) rc = write(reg::kFifoRst, 0);
  if (rc == 0) rc = write(reg::kUserCtrl, mag_on_ ? bits::kUserFifoEn | bits::kUserI2cMstEn : bits::kUserFifoEn);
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
                                         kFifoBytes, mag_on_ ? ak09916::kReadLength : size_t{0}};
    const size_t first = out.size();
    st = invensense::read_frames(dev_, regs, scale_, out, error, &ext_);
    if (st == source::ChipStatus::kOk && mag_on_) {
      uint8_t mst_status = 0;
      if ((rc = read(reg::kI2cMstStatus, &mst_status, 1)) != 0) {
        out.resize(first);
        error = fail(rc, "I2C_MST_STATUS");
        return source::ChipStatus::kIoError;
      }
      decode_mag(out, first, mst_status);
    }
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
