// kinema — retry with exponential back-off for device streams that failed:
// the first retry comes quickly (a glitch on the bus), later ones further
// apart (a sensor unplugged), and after max_attempts the stream gives up.
#pragma once
#include <cstdint>

namespace kinema::source {

struct BackoffSettings {
  /// Wait before the first retry, us. Default 100 ms.
  int64_t initial_us = 100000;
  /// Longest wait between retries, us. Default 5 s.
  int64_t max_us = 5000000;
  /// Factor between successive waits. Default 2.
  int64_t factor = 2;
  /// Failed attempts in a row before giving up; 0 = never give up. Default 8
  /// (about 0.1+0.2+...+5 s = 18 s of trying).
  int max_attempts = 8;
};

class Backoff {
 public:
  explicit Backoff(const BackoffSettings& s = {}) : s_(s), next_us_(s.initial_us) {}
  /// Records a failure; returns the wait before the next attempt.
  int64_t fail() {
    ++failures_;
    const int64_t wait = next_us_;
    next_us_ = next_us_ * s_.factor > s_.max_us ? s_.max_us : next_us_ * s_.factor;
    return wait;
  }
  /// A success: the next failure starts from the initial wait again.
  void reset() {
    failures_ = 0;
    next_us_ = s_.initial_us;
  }
  int failures() const { return failures_; }
  bool exhausted() const { return s_.max_attempts > 0 && failures_ >= s_.max_attempts; }

 private:
  BackoffSettings s_;
  int64_t next_us_;
  int failures_ = 0;
};

}  // namespace kinema::source
