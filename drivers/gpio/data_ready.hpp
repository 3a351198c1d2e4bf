// kinema — what paces a register IMU: a data-ready line (rising edges with
// the kernel's time stamps, libgpiod) or, with no line, a timer. The stream
// waits on it, then reads the FIFO and times the samples from the edges.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/source/clock.hpp"

namespace kinema::gpio {

enum class WaitResult : uint8_t {
  kReady,    ///< edges arrived (or the poll timer fired): read the chip now
  kTimeout,  ///< nothing within the timeout
  kError,    ///< the line failed (the message says how); the stream reopens it
};

class DataReady {
 public:
  virtual ~DataReady() = default;
  /// Opens the line (or timer); false with `error` set.
  virtual bool open(std::string& error) = 0;
  virtual void close() = 0;
  /// Waits at most `timeout_us`; on kReady appends the time stamp of each
  /// rising edge seen (us, CLOCK_MONOTONIC), oldest first; a timer appends
  /// the time it fired.
  virtual WaitResult wait(int64_t timeout_us, std::vector<int64_t>& edges_us, std::string& error) = 0;
  /// True for a real line: then each edge is one sample.
  virtual bool edges_are_samples() const = 0;
  virtual std::string name() const = 0;
};

/// No line: fires every `period_us` on the clock (sleeping until then).
class PollingDataReady final : public DataReady {
 public:
  PollingDataReady(source::Clock& clock, int64_t period_us) : clock_(clock), period_us_(period_us) {}
  bool open(std::string&) override {
    next_us_ = clock_.now_us();
    return true;
  }
  void close() override {}
  WaitResult wait(int64_t timeout_us, std::vector<int64_t>& edges_us, std::string&) override {
    const int64_t now = clock_.now_us();
    if (next_us_ > now + timeout_us) {
      clock_.sleep_us(timeout_us);
      return WaitResult::kTimeout;
    }
    clock_.sleep_us(next_us_ - now);
    const int64_t t = clock_.now_us();
    // Keep the beat, but do not try to catch up on ticks missed while busy.
    next_us_ = (next_us_ + period_us_ > t) ? next_us_ + period_us_ : t + period_us_;
    edges_us.push_back(t);
    return WaitResult::kReady;
  }
  bool edges_are_samples() const override { return false; }
  std::string name() const override { return "polling"; }

 private:
  source::Clock& clock_;
  int64_t period_us_;
  int64_t next_us_ = 0;
};

/// "gpiochip0:17" -> chip "gpiochip0", line 17; false when malformed.
bool parse_line_spec(const std::string& spec, std::string& chip, unsigned& line);

}  // namespace kinema::gpio
