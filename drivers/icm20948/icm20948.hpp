// kinema — ICM-20948 register driver: accelerometer, gyroscope and the
// AK09916 magnetometer, all through the FIFO. Registers live in banks: every
// access selects its bank first, remembering the current one so that a burst
// of bank-0 reads costs no extra writes.
//
// The AK09916 is read by the chip's own I2C master, not in bypass mode:
// I2C_SLV0 reads ST1..ST2 at every sample (the master runs at the gyroscope's
// ODR, DS-000189 I2C_MST_ODR_CONFIG) and those bytes go into the same FIFO
// frame as the accelerometer and gyroscope. Each magnetometer reading is
// thus timed by its frame, like the other two sensors. In bypass mode the
// host would read the AK09916 itself at poll time, and the reading could
// only be pinned to the newest sample of a batch (up to a poll period off)
// at the cost of an extra transaction per poll.
#pragma once
#include <string>
#include <vector>

#include "drivers/i2c/i2c_bus.hpp"
#include "drivers/icm20948/ak09916_registers.hpp"
#include "drivers/icm20948/icm20948_registers.hpp"
#include "drivers/invensense/invensense_fifo.hpp"
#include "drivers/source/chip.hpp"
#include "drivers/source/clock.hpp"

namespace kinema::icm20948 {

class Icm20948 final : public source::ImuChip {
 public:
  Icm20948(i2c::I2cBus& bus, uint8_t address, source::Clock& clock);
  const char* chip_name() const override { return "ICM-20948"; }
  bool init(const source::ImuChipConfig& config, std::string& error) override;
  float rate_hz() const override { return rate_hz_; }
  bool has_mag() const override { return mag_on_; }
  source::ChipStatus read_fifo(std::vector<ImuSample>& out, std::string& error) override;
  size_t fifo_capacity_samples() const override { return kFifoBytes / frame_bytes(); }
  void take_notices(std::vector<source::ChipNotice>& out) override;
  /// The magnetometer's rate (continuous mode chosen at init), Hz; 0 when off.
  float mag_rate_hz() const { return mag_on_ ? mag_rate_hz_ : 0.0f; }
  /// Magnetometer readings dropped for a magnetic overflow (ST2.HOFL).
  uint64_t mag_overflows() const { return mag_overflows_; }

  /// WHO_AM_I (bank 0, 0x00) at `address`, or -1 when nothing answers.
  static int who_am_i(i2c::I2cBus& bus, uint8_t address);

 private:
  int select(uint8_t bank);
  int read(Register r, uint8_t* out, size_t n);
  int write(Register r, uint8_t value);
  bool write_checked(Register r, uint8_t value, std::string& error);
  bool reset_fifo(std::string& error);
  std::string fail(int rc, const char* what);
  size_t frame_bytes() const { return invensense::kFrameBytes + (mag_on_ ? ak09916::kReadLength : 0); }
  /// Outcome of bringing up the magnetometer: on kAbsent the IMU goes on without it.
  enum class MagInit { kOk, kAbsent, kBusError };
  MagInit init_mag(std::string& error);
  /// One AK09916 register access through I2C_SLV4; `absent` tells a
  /// magnetometer that does not answer from a failing host bus.
  bool slv4_transfer(uint8_t ak_reg, bool is_read, uint8_t& value, bool& absent, std::string& error);
  /// Magnetometer readings of the frames out[first..] from ext_.
  void decode_mag(std::vector<ImuSample>& out, size_t first, uint8_t mst_status);
  void notice(source::SourceError code, std::string message);

  i2c::RegisterDevice dev_;
  source::Clock& clock_;
  int bank_ = -1;  ///< bank selected in the chip, -1 = unknown
  invensense::FifoScale scale_{};
  float rate_hz_ = 0.0f;
  bool mag_on_ = false;
  float mag_rate_hz_ = 0.0f;
  bool nack_before_ = false;     ///< I2C_SLV0_NACK seen in the previous status read
  bool mag_silent_ = false;      ///< the loss of the magnetometer was reported
  bool in_overflow_ = false;     ///< a magnetic overflow was reported and goes on
  uint64_t mag_overflows_ = 0;
  std::vector<uint8_t> ext_;     ///< the FIFO frames' magnetometer bytes
  std::vector<source::ChipNotice> notices_;
};

}  // namespace kinema::icm20948
