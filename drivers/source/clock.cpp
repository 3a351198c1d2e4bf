#include "drivers/source/clock.hpp"

#include <cerrno>
#include <ctime>

namespace kinema::source {

namespace {
constexpr int64_t kUsPerS = 1000000;
constexpr int64_t kNsPerUs = 1000;
}  // namespace

int64_t SystemClock::now_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * kUsPerS + ts.tv_nsec / kNsPerUs;
}

void SystemClock::sleep_us(int64_t us) {
  if (us <= 0) return;
  timespec req{static_cast<time_t>(us / kUsPerS), static_cast<long>((us % kUsPerS) * kNsPerUs)};
  timespec rem{};
  while (nanosleep(&req, &rem) != 0 && errno == EINTR) {
    // A signal (Ctrl-C) ends the sleep early: the caller checks its stop flag.
    return;
  }
}

}  // namespace kinema::source
