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
      (rc = dev_.write_u8(reg::kPwrCtrl, bits::kPressEn | bits::kTempEn | bits::kModeNormal)) != 0) {
    return fail(rc, "configuration");
  }
  uint8_t err = 0;
  if ((rc = dev_.read_u8(reg::kErrReg, err)) != 0) return fail(rc, "ERR_REG");
  if (err & bits::kErrMask) {
    error = dev_.name() + ": configuration refused (ERR_REG = " + std::to_string(err) + ")";
    return false;
  }
  return true;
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
  const double t = compensate_temperature(calib_, le24(d + 3));
  const double p_pa = compensate_pressure(calib_, le24(d), t);
  temperature_c_ = static_cast<float>(t);
  pressure_hpa = static_cast<float>(p_pa) / kPaPerHpa;
  return source::ChipStatus::kOk;
}

}  // namespace kinema::bmp388
