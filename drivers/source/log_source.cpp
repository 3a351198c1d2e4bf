#include "drivers/source/log_source.hpp"

#include <cstdlib>
#include <exception>

namespace kinema::source {

namespace {
/// The reader's messages are "NAME:LINE: reason"; the line follows NAME.
uint64_t line_of(const std::string& message, const std::string& name) {
  if (message.size() <= name.size() || message.compare(0, name.size(), name) != 0 ||
      message[name.size()] != ':') {
    return 0;
  }
  constexpr int kBase = 10;
  return std::strtoull(message.c_str() + name.size() + 1, nullptr, kBase);
}
}  // namespace

LogSampleSource::LogSampleSource() {
  reader_.set_diagnostic_sink([this](const std::string& msg) {
    SourceItem item;
    item.kind = SourceItem::Kind::kIssue;
    item.issue.t_us = last_t_us_;
    item.issue.sensor = SensorId::kImu;
    item.issue.code = SourceError::kMalformedRow;
    item.issue.line = line_of(msg, reader_.name());
    item.issue.message = msg;
    pending_.push_back(std::move(item));
    ++stats_.skipped;
  });
}

bool LogSampleSource::open(const std::string& path) {
  try {
    if (!reader_.open(path)) return false;
  } catch (const std::exception& e) {
    error_ = e.what();
    return false;
  }
  after_open();
  return true;
}

bool LogSampleSource::open_memory(std::string data, const std::string& name) {
  try {
    if (!reader_.open_memory(std::move(data), name)) return false;
  } catch (const std::exception& e) {
    error_ = e.what();
    return false;
  }
  after_open();
  return true;
}

void LogSampleSource::after_open() {
  const float hz = reader_.nominal_rate_hz();
  if (hz > 0.0f) rate_hz_ = hz;
}

bool LogSampleSource::next(SourceItem& item) {
  try {
    log::LogRow row;
    while (pending_.empty()) {
      if (stop_ || !reader_.next(row)) break;
      last_t_us_ = row.t_us;
      if (row_hook_) row_hook_(row);
      if (row.has_pressure) {
        SourceItem b;
        b.kind = SourceItem::Kind::kBaro;
        b.baro.t_us = row.t_us;
        b.baro.pressure_hpa = static_cast<float>(row.pressure_hpa);
        pending_.push_back(b);
      }
      if (row.has_accel) {
        SourceItem s;
        s.kind = SourceItem::Kind::kImu;
        s.imu.t_us = row.t_us;
        s.imu.accel_mps2 = row.accel_mps2;
        s.imu.has_gyro = row.has_gyro;
        if (row.has_gyro) s.imu.gyro_rps = row.gyro_rps;
        if (row.has_mag) {
          s.imu.has_mag = true;
          s.imu.mag_ut = row.mag_ut;
        } else if (pending_mag_) {
          s.imu.has_mag = true;
          s.imu.mag_ut = pending_mag_ut_;
        }
        pending_mag_ = false;
        pending_.push_back(s);
      } else if (row.has_mag) {
        pending_mag_ = true;
        pending_mag_ut_ = row.mag_ut;
      }
    }
  } catch (const std::exception& e) {
    error_ = e.what();
  } catch (...) {
    error_ = "unknown error while reading";
  }
  if (pending_.empty()) return false;
  item = std::move(pending_.front());
  pending_.pop_front();
  stats_.count(item);
  return true;
}

}  // namespace kinema::source
