#include "drivers/iio/iio_streams.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace kinema::iio {

namespace {
constexpr double kUsPerNs = 1e-3;
constexpr double kUtPerGauss = 100.0;
constexpr double kHpaPerKpa = 10.0;
constexpr float kDefaultBaroRateHz = 10.0f;
constexpr size_t kReadChunkBytes = 4096;
constexpr int64_t kUsPerMs = 1000;
constexpr const char* kMonotonic = "monotonic";
/// A barometer buffer is read every this many sample periods.
constexpr int64_t kBaroReadPeriods = 4;

std::string errno_text(int e) { return std::strerror(e); }
bool absent(int e) { return e == ENOENT || e == ENODEV || e == ENXIO; }

/// Per-channel attribute, else the attribute shared by the channel type
/// (in_accel_x_scale, else in_accel_scale).
bool read_attr(const std::string& dir, const ScanChannel& c, const char* attr, double& out) {
  if (read_number(dir + "/" + c.name + "_" + attr, out)) return true;
  return read_number(dir + "/in_" + c.kind + "_" + attr, out);
}
}  // namespace

IioBufferStream::IioBufferStream(std::string which, SensorId sensor, const IioOptions& options, source::Clock& clock,
                                 const source::StreamSettings& settings)
    : DeviceStream("iio:" + which, sensor, clock, settings), which_(std::move(which)), options_(options) {}

int64_t IioBufferStream::next_due_us() const {
  if (sensor() != SensorId::kBaro) return INT64_MAX;
  return up() ? next_read_us_ : INT64_MIN;
}

IioBufferStream::~IioBufferStream() { close(); }

source::DeviceStream::Outcome IioBufferStream::setup_channels(const DeviceInfo& dev) {
  channels_.clear();
  const std::string se = dev.sysfs_dir + "/scan_elements/";
  for (const std::string& name : dev.scan_elements) {
    std::string kind;
    int axis = -1;
    if (!parse_channel_name(name, kind, axis)) continue;
    const bool baro = sensor() == SensorId::kBaro;
    const bool wanted = kind == "timestamp" || (baro ? kind == "pressure"
                                                     : kind == "accel" || kind == "anglvel" || kind == "magn");
    int e = write_text(se + name + "_en", wanted ? "1" : "0");
    if (!wanted) continue;
    std::string en;
    if (e == 0) e = read_trimmed(se + name + "_en", en);
    if (e != 0) return Outcome::fail(absent(e) ? source::SourceError::kDeviceLost : source::SourceError::kIoError,
                                     dev.sysfs_dir + ": " + name + "_en: " + errno_text(e));
    if (en != "1") return Outcome::fail(source::SourceError::kConfig, dev.sysfs_dir + ": " + name + " did not enable");
    ScanChannel c;
    c.name = name;
    c.kind = kind;
    c.axis = axis;
    double index = 0;
    std::string type;
    if (!read_number(se + name + "_index", index) || read_trimmed(se + name + "_type", type) != 0 ||
        !parse_scan_type(type, c.type)) {
      return Outcome::fail(source::SourceError::kConfig,
                           dev.sysfs_dir + ": " + name + ": unreadable _index or _type '" + type + "'");
    }
    c.index = static_cast<unsigned>(index);
    if (kind != "timestamp") {
      read_attr(dev.sysfs_dir, c, "scale", c.scale);
      read_attr(dev.sysfs_dir, c, "offset", c.offset);
    }
    channels_.push_back(std::move(c));
  }
  scan_bytes_ = layout_scan(channels_);
  for (int& i : accel_) i = -1;
  for (int& i : gyro_) i = -1;
  for (int& i : magn_) i = -1;
  timestamp_ = pressure_ = -1;
  for (size_t i = 0; i < channels_.size(); ++i) {
    const ScanChannel& c = channels_[i];
    if (c.kind == "pressure") pressure_ = static_cast<int>(i);
    int* slot = c.kind == "accel" ? accel_ : c.kind == "anglvel" ? gyro_ : c.kind == "magn" ? magn_ : nullptr;
    if (c.kind == "timestamp") timestamp_ = static_cast<int>(i);
    if (slot == nullptr) continue;
    if (c.axis >= 0) {
      slot[c.axis] = static_cast<int>(i);
    } else if (c.type.repeat == 3) {
      // One element with three values (x, y, z): marked by a negative slot.
      for (int a = 0; a < 3; ++a) slot[a] = -2 - static_cast<int>(i);
    }
  }
  const auto complete = [](const int* s) { return s[0] != -1 && s[1] != -1 && s[2] != -1; };
  if (sensor() == SensorId::kBaro) {
    if (pressure_ < 0 || scan_bytes_ == 0) {
      return Outcome::fail(source::SourceError::kConfig, dev.sysfs_dir + ": no in_pressure scan element");
    }
    return Outcome::fine();
  }
  if (!complete(accel_) || scan_bytes_ == 0) {
    return Outcome::fail(source::SourceError::kConfig, dev.sysfs_dir + ": no in_accel_x/y/z scan elements");
  }
  if (!complete(gyro_)) gyro_[0] = gyro_[1] = gyro_[2] = -1;
  has_mag_ = complete(magn_);
  return Outcome::fine();
}

source::DeviceStream::Outcome IioBufferStream::open_device() {
  pending_.clear();
  ts_offset_known_ = false;
  if (!find_device(options_.sysfs_root, which_, dev_)) {
    return Outcome::fail(source::SourceError::kDeviceLost, "iio:" + which_ + ": no such device under " +
                                                               options_.sysfs_root);
  }
  if (!dev_.has_buffer) {
    return Outcome::fail(source::SourceError::kConfig, dev_.sysfs_dir + " (" + dev_.name + ") has no buffer");
  }
  const std::string dir = dev_.sysfs_dir;
  // Scan elements and the trigger can change only while the buffer is off.
  write_text(dir + "/buffer/enable", "0");
  Outcome o = setup_channels(dev_);
  if (!o.ok) return o;
  rate_hz_ = 0.0f;
  const std::string freq_paths[] = {
      dir + "/sampling_frequency",
      dir + (sensor() == SensorId::kBaro ? "/in_pressure_sampling_frequency" : "/in_accel_sampling_frequency")};
  for (const std::string& p : freq_paths) {
    if (!file_exists(p)) continue;
    if (options_.rate_hz > 0.0f) write_text(p, std::to_string(options_.rate_hz));
    double hz = 0;
    if (read_number(p, hz) && hz > 0) rate_hz_ = static_cast<float>(hz);
    break;
  }
  if (rate_hz_ <= 0.0f) rate_hz_ = options_.rate_hz;
  // Time stamps on CLOCK_MONOTONIC (the default is realtime), so that they
  // share a base with the other streams; else they are mapped at the first scan.
  std::string clk;
  if (file_exists(dir + "/current_timestamp_clock")) {
    write_text(dir + "/current_timestamp_clock", kMonotonic);
    read_trimmed(dir + "/current_timestamp_clock", clk);
  }
  ts_monotonic_ = clk == kMonotonic;
  const std::string trig_path = dir + "/trigger/current_trigger";
  if (file_exists(trig_path)) {
    std::string current;
    read_trimmed(trig_path, current);
    std::string want = options_.trigger;
    if (want.empty() && current.empty()) {
      // The device's own data-ready trigger, named "<name>-dev<N>" by most drivers.
      const std::string own = dev_.name + "-dev" + std::to_string(dev_.index);
      for (int i = 0; i < 64 && want.empty(); ++i) {
        std::string tname;
        if (read_trimmed(options_.sysfs_root + "/trigger" + std::to_string(i) + "/name", tname) == 0 && tname == own) {
          want = own;
        }
      }
    }
    if (!want.empty() && want != current) {
      const int e = write_text(trig_path, want);
      if (e != 0) return Outcome::fail(source::SourceError::kConfig, trig_path + ": " + want + ": " + errno_text(e));
    }
  }
  if (file_exists(dir + "/buffer/length")) write_text(dir + "/buffer/length", std::to_string(options_.buffer_length));
  int e = write_text(dir + "/buffer/enable", "1");
  std::string en;
  if (e == 0) e = read_trimmed(dir + "/buffer/enable", en);
  if (e != 0 || en != "1") {
    return Outcome::fail(source::SourceError::kConfig,
                         dir + "/buffer/enable: " + (e != 0 ? errno_text(e) : "did not turn on"));
  }
  const std::string node = options_.dev_root + "/iio:device" + std::to_string(dev_.index);
  fd_ = ::open(node.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    e = errno;
    return Outcome::fail(absent(e) ? source::SourceError::kDeviceLost : source::SourceError::kIoError,
                         node + ": " + errno_text(e));
  }
  next_read_us_ = clock_.now_us();
  return Outcome::fine();
}

void IioBufferStream::close_device() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!dev_.sysfs_dir.empty()) write_text(dev_.sysfs_dir + "/buffer/enable", "0");
}

source::DeviceStream::Outcome IioBufferStream::read_some(int64_t timeout_us) {
  if (sensor() == SensorId::kBaro) {
    const float rate = rate_hz_ > 0.0f ? rate_hz_ : kDefaultBaroRateHz;
    next_read_us_ = clock_.now_us() + kBaroReadPeriods * static_cast<int64_t>(1e6f / rate);
  }
  pollfd p{fd_, POLLIN, 0};
  const int timeout_ms = static_cast<int>((timeout_us + kUsPerMs - 1) / kUsPerMs);
  const int r = ::poll(&p, 1, timeout_ms < 0 ? 0 : timeout_ms);
  if (r < 0) {
    if (errno == EINTR) return Outcome::fine();
    return Outcome::fail(source::SourceError::kIoError, name() + ": poll: " + errno_text(errno));
  }
  if (r == 0) return Outcome::fine();
  if (!(p.revents & POLLIN)) {
    return Outcome::fail(source::SourceError::kDeviceLost, name() + ": device node hung up");
  }
  uint8_t buf[kReadChunkBytes];
  const ssize_t n = ::read(fd_, buf, sizeof buf);
  if (n < 0) {
    const int e = errno;
    if (e == EAGAIN || e == EINTR) return Outcome::fine();
    return Outcome::fail(absent(e) ? source::SourceError::kDeviceLost : source::SourceError::kIoError,
                         name() + ": read: " + errno_text(e));
  }
  if (n == 0) return Outcome::fail(source::SourceError::kDeviceLost, name() + ": end of data (device gone)");
  pending_.insert(pending_.end(), buf, buf + n);
  decode_scans();
  return Outcome::fine();
}

void IioBufferStream::decode_scans() {
  const size_t count = pending_.size() / scan_bytes_;
  const int64_t now = clock_.now_us();
  const int64_t period_us = rate_hz_ > 0.0f ? static_cast<int64_t>(1e6f / rate_hz_) : 0;
  const auto value = [&](const int* slot, int axis, const uint8_t* scan) {
    const int s = slot[axis];
    if (s >= 0) return decode_value(channels_[static_cast<size_t>(s)], scan);
    return decode_value(channels_[static_cast<size_t>(-2 - s)], scan, static_cast<unsigned>(axis));
  };
  for (size_t k = 0; k < count; ++k) {
    const uint8_t* scan = pending_.data() + k * scan_bytes_;
    if (sensor() == SensorId::kBaro) {
      BaroSample b;
      b.pressure_hpa = static_cast<float>(decode_value(channels_[static_cast<size_t>(pressure_)], scan) * kHpaPerKpa);
      b.t_us = scan_time_us(scan, k, count, now, period_us);
      emit_baro(b);
      continue;
    }
    ImuSample s;
    s.accel_mps2 = Vec3(static_cast<float>(value(accel_, 0, scan)), static_cast<float>(value(accel_, 1, scan)),
                        static_cast<float>(value(accel_, 2, scan)));
    s.has_gyro = gyro_[0] != -1;
    if (s.has_gyro) {
      s.gyro_rps = Vec3(static_cast<float>(value(gyro_, 0, scan)), static_cast<float>(value(gyro_, 1, scan)),
                        static_cast<float>(value(gyro_, 2, scan)));
    }
    if (has_mag_) {
      s.has_mag = true;
      s.mag_ut = Vec3(static_cast<float>(value(magn_, 0, scan) * kUtPerGauss),
                      static_cast<float>(value(magn_, 1, scan) * kUtPerGauss),
                      static_cast<float>(value(magn_, 2, scan) * kUtPerGauss));
    }
    s.t_us = scan_time_us(scan, k, count, now, period_us);
    emit_imu(s);
  }
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<long>(count * scan_bytes_));
}

int64_t IioBufferStream::scan_time_us(const uint8_t* scan, size_t k, size_t count, int64_t now, int64_t period_us) {
  if (timestamp_ < 0) return now - static_cast<int64_t>(count - 1 - k) * period_us;
  const int64_t ts_us = static_cast<int64_t>(
      static_cast<double>(decode_raw(channels_[static_cast<size_t>(timestamp_)], scan)) * kUsPerNs);
  if (!ts_monotonic_ && !ts_offset_known_) {
    ts_offset_us_ = now - ts_us;  // map another clock onto ours at the first scan
    ts_offset_known_ = true;
  }
  return ts_monotonic_ ? ts_us : ts_us + ts_offset_us_;
}

IioPressureChip::IioPressureChip(std::string which, std::string sysfs_root)
    : which_(std::move(which)), root_(std::move(sysfs_root)) {}

bool IioPressureChip::init(float rate_hz, std::string& error) {
  DeviceInfo dev;
  if (!find_device(root_, which_, dev)) {
    error = "iio:" + which_ + ": no such device under " + root_;
    return false;
  }
  const std::string dir = dev.sysfs_dir;
  raw_ = false;
  scale_ = 1.0;
  offset_ = 0.0;
  if (file_exists(dir + "/in_pressure_input")) {
    value_path_ = dir + "/in_pressure_input";
  } else if (file_exists(dir + "/in_pressure_raw")) {
    value_path_ = dir + "/in_pressure_raw";
    raw_ = true;
    read_number(dir + "/in_pressure_scale", scale_);
    read_number(dir + "/in_pressure_offset", offset_);
  } else {
    error = dir + " (" + dev.name + ") has no in_pressure_input or in_pressure_raw";
    return false;
  }
  rate_hz_ = rate_hz > 0.0f ? rate_hz : kDefaultBaroRateHz;
  if (file_exists(dir + "/sampling_frequency")) write_text(dir + "/sampling_frequency", std::to_string(rate_hz_));
  return true;
}

source::ChipStatus IioPressureChip::read(float& pressure_hpa, std::string& error) {
  std::string text;
  const int e = read_trimmed(value_path_, text);
  if (e != 0) {
    error = value_path_ + ": " + errno_text(e);
    return absent(e) ? source::ChipStatus::kLost : source::ChipStatus::kIoError;
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') {
    error = value_path_ + ": not a number: '" + text + "'";
    return source::ChipStatus::kBadData;
  }
  const double kpa = raw_ ? (v + offset_) * scale_ : v;
  pressure_hpa = static_cast<float>(kpa * kHpaPerKpa);
  return source::ChipStatus::kOk;
}

}  // namespace kinema::iio
