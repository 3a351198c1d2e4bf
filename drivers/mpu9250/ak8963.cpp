#include "drivers/mpu9250/ak8963.hpp"

#include "drivers/mpu9250/ak8963_registers.hpp"

namespace kinema::ak8963 {

namespace {
int16_t le16(const uint8_t* p) { return static_cast<int16_t>(static_cast<uint16_t>(p[1] << 8 | p[0])); }
}  // namespace

Ak8963::Ak8963(i2c::I2cBus& bus, source::Clock& clock) : dev_(bus, kAddress), clock_(clock) {}

bool Ak8963::init(std::string& error) {
  const auto fail = [&](int rc, const char* what) {
    error = dev_.name() + " (AK8963): " + what + ": " + i2c::describe_errno(rc);
    return false;
  };
  uint8_t wia = 0;
  int rc = dev_.read_u8(reg::kWia, wia);
  if (rc != 0) return fail(rc, "WIA");
  if (wia != kWiaValue) {
    error = dev_.name() + ": AK8963 WIA is " + std::to_string(wia) + ", not " + std::to_string(kWiaValue);
    return false;
  }
  if ((rc = dev_.write_u8(reg::kCntl2, bits::kCntl2Srst)) != 0) return fail(rc, "soft reset");
  clock_.sleep_us(kModeChangeWaitUs);
  // Fuse ROM access, read ASA, power down, then continuous mode: every mode
  // change passes through power-down (§6.3).
  if ((rc = dev_.write_u8(reg::kCntl1, bits::kModeFuseRom)) != 0) return fail(rc, "fuse ROM mode");
  clock_.sleep_us(kModeChangeWaitUs);
  uint8_t asa[3];
  if ((rc = dev_.read(reg::kAsax, asa, 3)) != 0) return fail(rc, "ASA");
  adjust_ = Vec3((asa[0] - kAsaOffset) / kAsaHalfRange + 1.0f, (asa[1] - kAsaOffset) / kAsaHalfRange + 1.0f,
                 (asa[2] - kAsaOffset) / kAsaHalfRange + 1.0f);
  if ((rc = dev_.write_u8(reg::kCntl1, bits::kModePowerDown)) != 0) return fail(rc, "power down");
  clock_.sleep_us(kModeChangeWaitUs);
  if ((rc = dev_.write_u8(reg::kCntl1, bits::kCntl1Bit16 | bits::kModeContinuous2)) != 0) {
    return fail(rc, "continuous mode");
  }
  return true;
}

source::ChipStatus Ak8963::read(Vec3& mag_ut, std::string& error) {
  uint8_t st1 = 0;
  int rc = dev_.read_u8(reg::kSt1, st1);
  if (rc == 0 && !(st1 & bits::kSt1Drdy)) return source::ChipStatus::kNotReady;
  // HXL..HZH and ST2 in one read: reading ST2 releases the data lock (§6.4.3).
  uint8_t d[7];
  if (rc == 0) rc = dev_.read(reg::kHxl, d, sizeof d);
  if (rc != 0) {
    error = dev_.name() + " (AK8963): " + i2c::describe_errno(rc);
    return source::ChipStatus::kIoError;
  }
  if (d[6] & bits::kSt2Hofl) {
    error = dev_.name() + ": AK8963 magnetic sensor overflow (HOFL)";
    return source::ChipStatus::kBadData;
  }
  const Vec3 raw(le16(d), le16(d + 2), le16(d + 4));
  const Vec3 m(raw.x * adjust_.x * kUtPerLsb16, raw.y * adjust_.y * kUtPerLsb16, raw.z * adjust_.z * kUtPerLsb16);
  // PS-MPU-9250A-01 §9.1: the magnetometer's x is the accelerometer's y, its
  // y the accelerometer's x, and its z points the other way.
  mag_ut = Vec3(m.y, m.x, -m.z);
  return source::ChipStatus::kOk;
}

}  // namespace kinema::ak8963
