// kinema — device streams over register chips: an IMU paced by a data-ready
// line (or a poll timer) whose FIFO is read after each wake-up, and a
// barometer read on a schedule. Both own their bus and chip.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "drivers/gpio/data_ready.hpp"
#include "drivers/i2c/i2c_bus.hpp"
#include "drivers/source/chip.hpp"
#include "drivers/source/device_stream.hpp"

namespace kinema::source {

/// Samples in one FIFO read are timed from the data-ready edges: one edge per
/// sample when there are enough of them, else backwards from the newest edge
/// (or the poll time) at the nominal period.
class RegisterImuStream final : public DeviceStream {
 public:
  /// `bus` is the bus `chip` talks on (kept alive here; its last error tells
  /// an absent chip from a failing bus); `drdy` null = poll every `poll_period_us` (0 = a quarter of the FIFO's span,
  /// at most 20 ms).
  RegisterImuStream(std::string name, std::unique_ptr<i2c::I2cBus> bus, std::unique_ptr<ImuChip> chip,
                    std::unique_ptr<gpio::DataReady> drdy, const ImuChipConfig& config, Clock& clock,
                    const StreamSettings& settings, int64_t poll_period_us = 0);
  ~RegisterImuStream() override;
  bool has_mag() const override { return chip_->has_mag(); }
  ImuChip& chip() { return *chip_; }

 private:
  Outcome open_device() override;
  Outcome read_some(int64_t timeout_us) override;
  void close_device() override;

  std::unique_ptr<i2c::I2cBus> bus_;
  std::unique_ptr<ImuChip> chip_;
  std::unique_ptr<gpio::DataReady> drdy_;
  ImuChipConfig config_;
  int64_t poll_period_us_;
  bool polling_;
  std::vector<int64_t> edges_us_;
  std::vector<ImuSample> batch_;
  std::vector<ChipNotice> notices_;
};

/// A barometer read on a schedule: one reading per output period from its
/// data registers, or, for a chip with a FIFO, a burst every few periods
/// whose measurements are timed by their count and the output rate, slewed
/// slowly to the host clock (the chip's oscillator is not the host's).
class PolledBaroStream final : public DeviceStream {
 public:
  /// `bus` may be null for chips that are not on I2C (an IIO pressure channel).
  PolledBaroStream(std::string name, std::unique_ptr<i2c::I2cBus> bus, std::unique_ptr<BaroChip> chip,
                   float rate_hz, Clock& clock, const StreamSettings& settings);
  ~PolledBaroStream() override;
  int64_t next_due_us() const override { return up() ? next_read_us_ : INT64_MIN; }
  BaroChip& chip() { return *chip_; }

 private:
  Outcome open_device() override;
  Outcome read_some(int64_t timeout_us) override;
  void close_device() override {}

  Outcome read_fifo_burst(int64_t now);

  std::unique_ptr<i2c::I2cBus> bus_;
  std::unique_ptr<BaroChip> chip_;
  float requested_rate_hz_;
  int64_t period_us_ = 0;      ///< output period
  int64_t read_every_us_ = 0;  ///< time between reads
  int64_t next_read_us_ = 0;
  bool timed_ = false;           ///< last_frame_us_ holds the previous FIFO frame's time
  int64_t last_frame_us_ = 0;
  std::vector<float> burst_;
};

/// The SourceError for a failed bus operation: kDeviceLost when the chip or
/// adapter is absent, else kIoError.
SourceError error_for_bus(const i2c::I2cBus* bus);

}  // namespace kinema::source
