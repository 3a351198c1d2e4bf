// kinema — time for device sources: the host's monotonic clock, or a manual
// clock that tests advance by hand (sleeping on it moves time forward at once,
// so a simulated chip fills its FIFO without the test waiting in real time).
#pragma once
#include <cstdint>
#include <functional>

namespace kinema::source {

class Clock {
 public:
  virtual ~Clock() = default;
  /// Microseconds in the clock's own base (CLOCK_MONOTONIC for the system
  /// clock: the base of libgpiod's edge time stamps and of IIO's "monotonic").
  virtual int64_t now_us() = 0;
  /// Sleeps (at least) `us` microseconds; 0 or less returns at once.
  virtual void sleep_us(int64_t us) = 0;
};

/// CLOCK_MONOTONIC and nanosleep.
class SystemClock final : public Clock {
 public:
  int64_t now_us() override;
  void sleep_us(int64_t us) override;
};

/// Time moves only by sleep_us() and advance(); `on_advance` (optional) runs
/// after every move, so that simulated hardware can follow the time.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(int64_t start_us = 0) : now_us_(start_us) {}
  int64_t now_us() override { return now_us_; }
  void sleep_us(int64_t us) override { advance(us > 0 ? us : 0); }
  void advance(int64_t us) {
    now_us_ += us;
    if (on_advance) on_advance(now_us_);
  }
  std::function<void(int64_t now_us)> on_advance;

 private:
  int64_t now_us_;
};

}  // namespace kinema::source
