#include "drivers/bmp388/bmp388.hpp"

#include "drivers/bmp388/bmp388_registers.hpp"

namespace kinema::bmp388 {

namespace {
constexpr double kUsPerS = 1e6;
constexpr float kPaPerHpa = 100.0f;
constexpr int kMaxOsrP = 5;  ///< x32
uint32_t le24(const uint8_t* p) { return static_cast<uint32_t>(p[2]) << 16 | p[1] << 8 | p[0]; }
int64_t measurement_us(int osr_p, int osr_t) {
  return kMeasBaseUs + kMeasPressUs + (int64_t{1} << osr_p) * kMeasPerOsrUs + kMeasTempUs +
         (int64_t{1} << osr_t) * kMeasPerOsrUs;
}
}  // namespace

Bmp388::Bmp388(i2c::I2cBus& bus, uint8_t address, source::Clock& clock) : dev_(bus, address), clock_(clock) {}

int Bmp388::chip_id(i2c::I2cBus& bus, uint8_t address) {
  i2c::RegisterDevice dev(bus, address);
  uint8_t v = 0;
  return dev.read_u8(reg::kChipId, v) == 0 ? v : -1;
}

bool Bmp388::init(float rate_hz, std::string& error) {
  const auto fail = [&](int rc, const char* what) {
    error = dev_.name() + ": " + what + ": " + i2c::describe_errno(rc);
    return false;
  };
  uint8_t id = 0;
  int rc = dev_.read_u8(reg::kChipId, id);
  if (rc != 0) return fail(rc, "chip id");
  if (id != kChipIdBmp388 && id != kChipIdBmp390) {
    error = dev_.name() + ": chip id is " + std::to_string(id) + ", not a BMP388 (0x50) or BMP390 (0x60)";
    return false;
  }
  name_ = id == kChipIdBmp388 ? "BMP388" : "BMP390";
  uint8_t status = 0;
  if ((rc = dev_.read_u8(reg::kStatus, status)) != 0) return fail(rc, "status");
  if (!(status & bits::kStatusCmdRdy)) {
    error = dev_.name() + ": not ready for commands (STATUS.cmd_rdy = 0)";
    return false;
  }
  if ((rc = dev_.write_u8(reg::kCmd, kCmdSoftReset)) != 0) return fail(rc, "soft reset");
  clock_.sleep_us(kStartupUs);
  uint8_t cal[kCalibBytes];
  if ((rc = dev_.read(reg::kCalib, cal, sizeof cal)) != 0) return fail(rc, "calibration");
  const NvmCalibration nvm = parse_calibration(cal);
  if (nvm.t1 == 0) {
    error = dev_.name() + ": calibration reads as zero (NVM_PAR_T1)";
    return false;
  }
  calib_ = scale_calibration(nvm);
  // Output rate: 200 Hz / 2^odr_sel, the nearest at or below the request.
  int odr = 0;
  while (odr < kMaxOdrSel && kMaxOdrHz / static_cast<float>(1 << (odr + 1)) >= rate_hz) ++odr;
  rate_hz_ = kMaxOdrHz / static_cast<float>(1 << odr);
  const int64_t period_us = static_cast<int64_t>(kUsPerS / rate_hz_);
  // The largest pressure oversampling whose measurement fits the period, or
  // the chip flags conf_err (§3.9.2; ERR_REG.conf_err).
  int osr_p = kMaxOsrP;
  while (osr_p > 0 && measurement_us(osr_p, kOsrT) >= period_us) --osr_p;
  const uint8_t osr = static_cast<uint8_t>(kOsrT << bits::kOsrTShift | osr_p);
  if ((rc = dev_.write_u8(reg::kOsr, osr)) != 0 || (rc = dev_.write_u8(reg::kOdr, static_cast<uint8_t>(odr))) != 0 ||
      (rc = dev_.write_u8(reg::kConfig, static_cast<uint8_t>(kIirCoef3 << bits::kIirShift))) != 0 ||
      // FIFO: pressure + temperature frames (the temperature is needed to
      // compensate), the filtered values, the sensor time after the last
      // frame, and stop when full: what it holds then stays whole and in order.
      (rc = dev_.write_u8(reg::kFifoConfig2, bits::kFifoDataFiltered)) != 0 ||
      (rc = dev_.write_u8(reg::kFifoConfig1, bits::kFifoMode | bits::kFifoStopOnFull | bits::kFifoTimeEn |
                                                 bits::kFifoPressEn | bits::kFifoTempEn)) != 0 ||
      (rc = dev_.write_u8(reg::kIntCtrl, bits::kFfullEn)) != 0 ||
      (rc = dev_.write_u8(reg::kPwrCtrl, bits::kPressEn | bits::kTempEn | bits::kModeNormal)) != 0) {
    return fail(rc, "configuration");
  }
  uint8_t err = 0;
  if ((rc = dev_.read_u8(reg::kErrReg, err)) != 0) return fail(rc, "ERR_REG");
  if (err & bits::kErrMask) {
    error = dev_.name() + ": configuration refused (ERR_REG = " + std::to_string(err) + ")";
    return false;
  }
  // Start from an empty FIFO: the first frame is the first measurement now.
  return flush_fifo(error);
}

size_t Bmp388::fifo_capacity_samples() const { return kFifoBytes / fifo::kPressTempFrameBytes; }

bool Bmp388::flush_fifo(std::string& error) {
  const int rc = dev_.write_u8(reg::kCmd, kCmdFifoFlush);
  uint8_t status = 0;  // and clear a stale ffull_int
  if (rc != 0 || dev_.read_u8(reg::kIntStatus, status) != 0) {
    error = dev_.name() + ": FIFO flush: " + i2c::describe_errno(rc != 0 ? rc : dev_.bus().last_error());
    return false;
  }
  return true;
}

float Bmp388::convert(uint32_t adc_p, uint32_t adc_t) {
  const double t = compensate_temperature(calib_, adc_t);
  temperature_c_ = static_cast<float>(t);
  return static_cast<float>(compensate_pressure(calib_, adc_p, t)) / kPaPerHpa;
}

source::ChipStatus Bmp388::parse_fifo(std::vector<float>& out, std::string& error) {
  const size_t n = buf_.size();
  size_t i = 0;
  while (i < n) {
    const uint8_t header = buf_[i];
    const size_t left = n - i - 1;
    const uint8_t* p = buf_.data() + i + 1;
    if (header == fifo::kEmptyFrame) return source::ChipStatus::kOk;  // nothing after it
    if (header == fifo::kPressTempFrame) {
      if (left < 2 * fifo::kValueBytes) return source::ChipStatus::kOk;  // not all there yet: never decoded
      out.push_back(convert(le24(p + fifo::kValueBytes), le24(p)));
      i += fifo::kPressTempFrameBytes;
    } else if (header == fifo::kSensorTimeFrame) {
      if (left < fifo::kValueBytes) return source::ChipStatus::kOk;
      sensor_time_ = le24(p);
      i += fifo::kSensorTimeFrameBytes;
    } else if (header == fifo::kConfigChangeFrame) {
      ++config_changes_;
      i += 1 + fifo::kControlBytes;
    } else if (header == fifo::kConfigErrorFrame) {
      error = dev_.name() + ": FIFO config-error frame (the chip refused a configuration)";
      return source::ChipStatus::kBadData;
    } else {
      // Temperature-only or pressure-only frames are never configured; any
      // other byte means the stream lost its framing.
      error = dev_.name() + ": FIFO frame header " + std::to_string(header) + " at byte " + std::to_string(i) +
              " is not one this configuration writes";
      return source::ChipStatus::kBadData;
    }
  }
  return source::ChipStatus::kOk;
}

source::ChipStatus Bmp388::read_fifo(std::vector<float>& pressures_hpa, std::string& error) {
  uint8_t status = 0;
  uint8_t len[2];
  int rc = dev_.read_u8(reg::kIntStatus, status);
  if (rc == 0) rc = dev_.read(reg::kFifoLength0, len, sizeof len);
  if (rc != 0) {
    error = dev_.name() + ": FIFO length: " + i2c::describe_errno(rc);
    return source::ChipStatus::kIoError;
  }
  const size_t count = static_cast<size_t>((len[1] & bits::kFifoLength1Mask) << 8 | len[0]);
  if (count > kFifoBytes) {
    error = dev_.name() + ": FIFO length " + std::to_string(count) + " exceeds the FIFO";
    return flush_fifo(error) ? source::ChipStatus::kBadData : source::ChipStatus::kIoError;
  }
  const bool full = (status & bits::kIntFfull) != 0 || count + fifo::kPressTempFrameBytes > kFifoBytes;
  // The whole content plus the sensor-time frame that follows the last one,
  // in bursts of at most one I2C message.
  constexpr size_t kMaxMessageBytes = 255;
  buf_.resize(count + fifo::kSensorTimeFrameBytes);
  for (size_t off = 0; off < buf_.size(); off += kMaxMessageBytes) {
    const size_t n = buf_.size() - off < kMaxMessageBytes ? buf_.size() - off : kMaxMessageBytes;
    if ((rc = dev_.read(reg::kFifoData, buf_.data() + off, n)) != 0) {
      error = dev_.name() + ": FIFO data: " + i2c::describe_errno(rc);
      return source::ChipStatus::kIoError;
    }
  }
  source::ChipStatus st = parse_fifo(pressures_hpa, error);
  if (st == source::ChipStatus::kOk && !full) return st;
  if (st == source::ChipStatus::kOk) {
    error = dev_.name() + ": FIFO full (INT_STATUS.ffull_int): measurements lost until it was flushed";
    st = source::ChipStatus::kOverflow;
  }
  std::string flush_error;
  if (!flush_fifo(flush_error)) {
    error += "; " + flush_error;
    return source::ChipStatus::kIoError;
  }
  return st;
}

source::ChipStatus Bmp388::read(float& pressure_hpa, std::string& error) {
  uint8_t status = 0;
  int rc = dev_.read_u8(reg::kStatus, status);
  uint8_t d[kDataBytes];
  if (rc == 0 && !(status & bits::kStatusDrdyPress)) return source::ChipStatus::kNotReady;
  if (rc == 0) rc = dev_.read(reg::kData0, d, sizeof d);
  if (rc != 0) {
    error = dev_.name() + ": data: " + i2c::describe_errno(rc);
    return source::ChipStatus::kIoError;
  }
  pressure_hpa = convert(le24(d), le24(d + 3));
  return source::ChipStatus::kOk;
}

}  // namespace kinema::bmp388
