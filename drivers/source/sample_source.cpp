#include "drivers/source/sample_source.hpp"

namespace kinema::source {

const char* source_error_name(SourceError e) {
  switch (e) {
    case SourceError::kMalformedRow: return "malformed_row";
    case SourceError::kIoError: return "io_error";
    case SourceError::kDeviceLost: return "device_lost";
    case SourceError::kFifoOverflow: return "fifo_overflow";
    case SourceError::kStalled: return "stalled";
    case SourceError::kBadData: return "bad_data";
    case SourceError::kConfig: return "config";
    case SourceError::kTimeAdjusted: return "time_adjusted";
    case SourceError::kGaveUp: return "gave_up";
  }
  return "unknown";
}

bool NominalRateCheck::add(int64_t interval_us) {
  if (nominal_hz_ <= 0.0f || n_ >= kSkipped + kIntervals || interval_us <= 0) return false;
  if (n_++ < kSkipped) return false;
  sum_us_ += interval_us;
  if (n_ < kSkipped + kIntervals) return false;
  constexpr double kUsPerS = 1e6;
  measured_hz_ = kUsPerS * kIntervals / static_cast<double>(sum_us_);
  const double ratio = nominal_hz_ / measured_hz_;
  wrong_ = ratio > kMismatch || ratio < 1.0 / kMismatch;
  return true;
}

}  // namespace kinema::source
