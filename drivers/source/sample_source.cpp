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

}  // namespace kinema::source
