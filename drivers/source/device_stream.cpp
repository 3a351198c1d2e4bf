#include "drivers/source/device_stream.hpp"

#include <exception>

namespace kinema::source {

DeviceStream::DeviceStream(std::string name, SensorId sensor, Clock& clock, const StreamSettings& settings)
    : clock_(clock), name_(std::move(name)), sensor_(sensor), settings_(settings), backoff_(settings.backoff) {}

void DeviceStream::issue(SourceError code, const std::string& message, int64_t lost_us) {
  if (out_ == nullptr) return;
  SourceItem item;
  item.kind = SourceItem::Kind::kIssue;
  item.issue.t_us = last_t_us_;
  item.issue.sensor = sensor_;
  item.issue.code = code;
  item.issue.lost_us = lost_us;
  item.issue.message = message;
  out_->push_back(std::move(item));
}

void DeviceStream::close() {
  if (up_) {
    try {
      close_device();
    } catch (...) {
      // Closing a device that went away: nothing left to release.
    }
  }
  up_ = false;
}

void DeviceStream::go_down(SourceError code, const std::string& message) {
  issue(code, message);
  close();
  const int64_t wait = backoff_.fail();
  retry_at_us_ = clock_.now_us() + wait;
  if (backoff_.exhausted()) {
    gave_up_ = true;
    issue(SourceError::kGaveUp, name_ + ": giving up after " + std::to_string(backoff_.failures()) +
                                    " failed attempts");
  }
}

bool DeviceStream::try_open() {
  Outcome o;
  try {
    o = open_device();
  } catch (const std::exception& e) {
    o = Outcome::fail(SourceError::kIoError, name_ + ": " + e.what());
  } catch (...) {
    o = Outcome::fail(SourceError::kIoError, name_ + ": unknown error while opening");
  }
  if (!o.ok) {
    try {
      close_device();
    } catch (...) {
    }
    go_down(o.code, o.message);
    return false;
  }
  up_ = true;
  sample_since_open_ = false;
  repeat_open_ = false;
  time_adjust_reported_ = false;
  last_progress_us_ = clock_.now_us();
  return true;
}

bool DeviceStream::start(std::string& error) {
  std::deque<SourceItem> sink;
  out_ = &sink;
  const bool ok = try_open();
  out_ = nullptr;
  if (!ok) {
    for (const SourceItem& i : sink) {
      if (i.issue.code != SourceError::kGaveUp) error = i.issue.message;
    }
    gave_up_ = false;
  }
  return ok;
}

int64_t DeviceStream::adjust_time(int64_t clock_t_us) {
  int64_t t = clock_t_us - origin_us_;
  if (any_sample_ && t <= last_t_us_) {
    // Kernel and bus latencies can put a sample at or before the previous
    // one (a batch timed backwards from a late edge); the engine needs
    // strictly increasing times per sensor, so it is moved forward by 1 us.
    if (!time_adjust_reported_) {
      issue(SourceError::kTimeAdjusted, name_ + ": a time stamp not after the previous one was moved forward");
      time_adjust_reported_ = true;
    }
    t = last_t_us_ + 1;
  }
  any_sample_ = true;
  last_t_us_ = t;
  return t;
}

void DeviceStream::emit_imu(ImuSample s) {
  repeat_open_ = false;
  last_progress_us_ = clock_.now_us();
  if (!sample_since_open_) backoff_.reset();
  sample_since_open_ = true;
  s.t_us = adjust_time(s.t_us);
  SourceItem item;
  item.kind = SourceItem::Kind::kImu;
  item.imu = s;
  out_->push_back(item);
}

void DeviceStream::emit_baro(BaroSample b) {
  repeat_open_ = false;
  last_progress_us_ = clock_.now_us();
  if (!sample_since_open_) backoff_.reset();
  sample_since_open_ = true;
  b.t_us = adjust_time(b.t_us);
  SourceItem item;
  item.kind = SourceItem::Kind::kBaro;
  item.baro = b;
  out_->push_back(item);
}

void DeviceStream::pump(int64_t timeout_us, std::deque<SourceItem>& out) {
  if (gave_up_) return;
  out_ = &out;
  if (!up_) {
    const int64_t now = clock_.now_us();
    if (now < retry_at_us_) {
      const int64_t wait = retry_at_us_ - now;
      clock_.sleep_us(wait < timeout_us ? wait : timeout_us);
      out_ = nullptr;
      return;
    }
    if (!try_open()) {
      out_ = nullptr;
      return;
    }
  }
  Outcome o;
  try {
    o = read_some(timeout_us);
  } catch (const std::exception& e) {
    o = Outcome::fail(SourceError::kIoError, name_ + ": " + e.what());
  } catch (...) {
    o = Outcome::fail(SourceError::kIoError, name_ + ": unknown error while reading");
  }
  if (!o.ok && o.fatal) {
    go_down(o.code, o.message);
  } else {
    if (!o.ok) {
      // The same fault again with no sample in between (a FIFO that stays
      // stuck) is one ERROR, not one per read; the stall check below then
      // reopens the device.
      const bool repeat = repeat_open_ && o.code == repeat_code_;
      if (!repeat) issue(o.code, o.message, o.lost_us);
      // A first overflow shows a live sensor and a slow reader: the clock of
      // the stall check restarts. Overflow after overflow does not.
      if (!repeat && o.code == SourceError::kFifoOverflow) last_progress_us_ = clock_.now_us();
      repeat_open_ = true;
      repeat_code_ = o.code;
    }
    const int64_t period_us = rate_hz_ > 0.0f ? static_cast<int64_t>(1e6f / rate_hz_) : kMinStallUs;
    int64_t stall_us = settings_.stall_timeout_us;
    if (stall_us <= 0) stall_us = kStallPeriods * period_us > kMinStallUs ? kStallPeriods * period_us : kMinStallUs;
    const int64_t silent_us = clock_.now_us() - last_progress_us_;
    if (silent_us > stall_us) {
      go_down(SourceError::kStalled,
              name_ + ": no sample for " + std::to_string(silent_us / 1000) + " ms; reopening");
    }
  }
  out_ = nullptr;
}

}  // namespace kinema::source
