#include "drivers/source/register_streams.hpp"

namespace kinema::source {

namespace {
constexpr float kUsPerS = 1e6f;
constexpr int64_t kMaxPollPeriodUs = 20000;
constexpr int64_t kPollFractionOfFifo = 4;
/// A barometer FIFO is read every this many output periods (a quarter of its
/// span at most): bursts of a few frames, latency well under the 0.5 s that
/// vertical motion needs.
constexpr int64_t kBaroFifoReadPeriods = 4;
/// The FIFO frames' count-and-rate times follow the host clock by this
/// fraction of their offset per burst (a 1 % fast or slow oscillator is then
/// tracked within about a period).
constexpr int64_t kBaroTimeSlewDivisor = 8;
/// An offset beyond this many periods (a stall, a lost read) re-anchors the
/// frame times on the host clock.
constexpr int64_t kBaroReanchorPeriods = 4;
}  // namespace

SourceError error_for_bus(const i2c::I2cBus* bus) {
  return bus != nullptr && i2c::is_absent_error(bus->last_error()) ? SourceError::kDeviceLost
                                                                    : SourceError::kIoError;
}

RegisterImuStream::RegisterImuStream(std::string name, std::unique_ptr<i2c::I2cBus> bus,
                                     std::unique_ptr<ImuChip> chip, std::unique_ptr<gpio::DataReady> drdy,
                                     const ImuChipConfig& config, Clock& clock, const StreamSettings& settings,
                                     int64_t poll_period_us)
    : DeviceStream(std::move(name), SensorId::kImu, clock, settings),
      bus_(std::move(bus)),
      chip_(std::move(chip)),
      drdy_(std::move(drdy)),
      config_(config),
      poll_period_us_(poll_period_us),
      polling_(drdy_ == nullptr) {}

RegisterImuStream::~RegisterImuStream() { close(); }

DeviceStream::Outcome RegisterImuStream::open_device() {
  std::string error;
  // The bus the chip talks on, for telling an absent chip from a bus error.
  if (!chip_->init(config_, error)) {
    const SourceError code = bus_ && bus_->last_error() != 0 ? error_for_bus(bus_.get()) : SourceError::kConfig;
    return Outcome::fail(code, error);
  }
  rate_hz_ = chip_->rate_hz();
  if (polling_) {
    // Poll often enough that the FIFO never fills: a quarter of its span.
    int64_t period = poll_period_us_;
    if (period <= 0) {
      period = static_cast<int64_t>(kUsPerS / rate_hz_) * static_cast<int64_t>(chip_->fifo_capacity_samples()) /
               kPollFractionOfFifo;
      if (period > kMaxPollPeriodUs) period = kMaxPollPeriodUs;
    }
    drdy_ = std::make_unique<gpio::PollingDataReady>(clock_, period);
  }
  if (!drdy_->open(error)) return Outcome::fail(SourceError::kIoError, error);
  edges_us_.clear();
  return Outcome::fine();
}

void RegisterImuStream::close_device() {
  if (drdy_) drdy_->close();
}

DeviceStream::Outcome RegisterImuStream::read_some(int64_t timeout_us) {
  // What the chip noticed at init or in the last read (a magnetometer that
  // stopped answering): reported, and the IMU goes on.
  notices_.clear();
  chip_->take_notices(notices_);
  for (const ChipNotice& n : notices_) report(n.code, n.message);
  std::string error;
  const gpio::WaitResult w = drdy_->wait(timeout_us, edges_us_, error);
  if (w == gpio::WaitResult::kError) return Outcome::fail(SourceError::kIoError, error);
  if (w == gpio::WaitResult::kTimeout) return Outcome::fine();
  batch_.clear();
  const ChipStatus st = chip_->read_fifo(batch_, error);
  const int64_t now = clock_.now_us();
  if (st == ChipStatus::kIoError) return Outcome::fail(error_for_bus(bus_.get()), error);
  if (st == ChipStatus::kLost) return Outcome::fail(SourceError::kDeviceLost, error);
  if (st == ChipStatus::kOverflow || st == ChipStatus::kBadData) {
    edges_us_.clear();
    return Outcome::fail(st == ChipStatus::kOverflow ? SourceError::kFifoOverflow : SourceError::kBadData,
                         error + "; FIFO reset, its samples dropped", false, now - last_sample_clock_us());
  }
  const size_t n = batch_.size();
  if (n == 0) {
    // Edges without data: keep no more of them than the FIFO could hold.
    const size_t keep = chip_->fifo_capacity_samples();
    if (edges_us_.size() > keep) edges_us_.erase(edges_us_.begin(), edges_us_.end() - static_cast<long>(keep));
    return Outcome::fine();
  }
  const int64_t period_us = static_cast<int64_t>(kUsPerS / rate_hz_);
  const bool per_edge = drdy_->edges_are_samples() && edges_us_.size() >= n;
  const int64_t newest = edges_us_.empty() ? now : edges_us_.back();
  for (size_t i = 0; i < n; ++i) {
    ImuSample s = batch_[i];
    s.t_us = per_edge ? edges_us_[edges_us_.size() - n + i] : newest - static_cast<int64_t>(n - 1 - i) * period_us;
    emit_imu(s);
  }
  edges_us_.clear();
  return Outcome::fine();
}

PolledBaroStream::PolledBaroStream(std::string name, std::unique_ptr<i2c::I2cBus> bus,
                                   std::unique_ptr<BaroChip> chip, float rate_hz, Clock& clock,
                                   const StreamSettings& settings)
    : DeviceStream(std::move(name), SensorId::kBaro, clock, settings),
      bus_(std::move(bus)),
      chip_(std::move(chip)),
      requested_rate_hz_(rate_hz) {}

PolledBaroStream::~PolledBaroStream() { close(); }

DeviceStream::Outcome PolledBaroStream::open_device() {
  std::string error;
  if (!chip_->init(requested_rate_hz_, error)) {
    const SourceError code = bus_ && bus_->last_error() != 0 ? error_for_bus(bus_.get()) : SourceError::kConfig;
    return Outcome::fail(bus_ ? code : SourceError::kDeviceLost, error);
  }
  rate_hz_ = chip_->rate_hz();
  period_us_ = static_cast<int64_t>(kUsPerS / rate_hz_);
  read_every_us_ = period_us_;
  if (chip_->has_fifo()) {
    const int64_t periods = static_cast<int64_t>(chip_->fifo_capacity_samples()) / kPollFractionOfFifo;
    read_every_us_ = period_us_ * (periods < kBaroFifoReadPeriods ? (periods > 1 ? periods : 1) : kBaroFifoReadPeriods);
  }
  timed_ = false;
  next_read_us_ = clock_.now_us() + read_every_us_;
  return Outcome::fine();
}

DeviceStream::Outcome PolledBaroStream::read_fifo_burst(int64_t now) {
  burst_.clear();
  std::string error;
  const ChipStatus st = chip_->read_fifo(burst_, error);
  const int64_t n = static_cast<int64_t>(burst_.size());
  if (n > 0) {
    // The newest frame was measured within the last period: on average half
    // a period before now.
    const int64_t host_first = now - period_us_ / 2 - (n - 1) * period_us_;
    int64_t first = host_first;
    if (timed_) {
      const int64_t counted_first = last_frame_us_ + period_us_;
      const int64_t offset = host_first - counted_first;
      const bool reanchor = offset > kBaroReanchorPeriods * period_us_ || offset < -kBaroReanchorPeriods * period_us_;
      if (st == ChipStatus::kOverflow) {
        first = counted_first;  // stopped when full: the oldest frames, right after the last read's
      } else {
        first = reanchor ? host_first : counted_first + offset / kBaroTimeSlewDivisor;
      }
      if (first <= last_frame_us_) first = last_frame_us_ + 1;
    }
    for (int64_t i = 0; i < n; ++i) {
      BaroSample b;
      b.t_us = first + i * period_us_;
      b.pressure_hpa = burst_[static_cast<size_t>(i)];
      emit_baro(b);
    }
    last_frame_us_ = first + (n - 1) * period_us_;
    timed_ = true;
  }
  if (st == ChipStatus::kIoError) return Outcome::fail(error_for_bus(bus_.get()), error);
  if (st == ChipStatus::kLost) return Outcome::fail(SourceError::kDeviceLost, error);
  if (st == ChipStatus::kOverflow || st == ChipStatus::kBadData) {
    // Flushed: the next frames are timed from the host clock again.
    timed_ = false;
    const int64_t lost = now - (n > 0 ? last_frame_us_ : last_sample_clock_us());
    return Outcome::fail(st == ChipStatus::kOverflow ? SourceError::kFifoOverflow : SourceError::kBadData,
                         error + "; FIFO flushed", false, st == ChipStatus::kOverflow ? lost : 0);
  }
  return Outcome::fine();
}

DeviceStream::Outcome PolledBaroStream::read_some(int64_t timeout_us) {
  int64_t now = clock_.now_us();
  if (now < next_read_us_) {
    const int64_t wait = next_read_us_ - now;
    clock_.sleep_us(wait < timeout_us ? wait : timeout_us);
    now = clock_.now_us();
    if (now < next_read_us_) return Outcome::fine();
  }
  // Keep the schedule, without bursts of catch-up reads after a delay.
  next_read_us_ = next_read_us_ + read_every_us_ > now ? next_read_us_ + read_every_us_ : now + read_every_us_;
  if (chip_->has_fifo()) return read_fifo_burst(now);
  float p_hpa = 0.0f;
  std::string error;
  const ChipStatus st = chip_->read(p_hpa, error);
  if (st == ChipStatus::kIoError) return Outcome::fail(error_for_bus(bus_.get()), error);
  if (st == ChipStatus::kLost) return Outcome::fail(SourceError::kDeviceLost, error);
  if (st == ChipStatus::kBadData) return Outcome::fail(SourceError::kBadData, error, false);
  if (st == ChipStatus::kOk) {
    BaroSample b;
    b.t_us = now;
    b.pressure_hpa = p_hpa;
    emit_baro(b);
  }
  return Outcome::fine();
}

}  // namespace kinema::source
