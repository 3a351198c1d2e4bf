// kinema — one sensor on this machine as a stream of items, with the fault
// handling every device needs in one place: (re)open with back-off after a
// failure, an issue for every fault, a stall check (no sample for a while:
// the device is reopened), and time stamps made strictly increasing. What
// is specific to a device (IIO buffer, register IMU, polled barometer) is
// open_device / read_some / close_device.
#pragma once
#include <cstdint>
#include <deque>
#include <string>

#include "drivers/source/backoff.hpp"
#include "drivers/source/clock.hpp"
#include "drivers/source/sample_source.hpp"

namespace kinema::source {

struct StreamSettings {
  BackoffSettings backoff;
  /// No sample for this long while the device is up means it stalled, us;
  /// 0 = 25 nominal sample periods, at least kMinStallUs. Default 0.
  int64_t stall_timeout_us = 0;
};

class DeviceStream {
 public:
  static constexpr int64_t kMinStallUs = 500000;
  static constexpr int64_t kStallPeriods = 25;

  DeviceStream(std::string name, SensorId sensor, Clock& clock, const StreamSettings& settings);
  virtual ~DeviceStream() = default;
  DeviceStream(const DeviceStream&) = delete;
  DeviceStream& operator=(const DeviceStream&) = delete;

  /// One step: when the device is down, wait for the retry time (at most
  /// `timeout_us`) and try to reopen; when up, read what arrives within
  /// `timeout_us`. New items go to the back of `out`.
  void pump(int64_t timeout_us, std::deque<SourceItem>& out);
  /// The first open, done at once; false with `error` set (the CLI fails fast
  /// on a device that is not there at all).
  bool start(std::string& error);
  /// When this stream wants its next pump (polled barometers), clock time;
  /// INT64_MAX when it blocks in its own wait (IMU streams).
  virtual int64_t next_due_us() const { return INT64_MAX; }
  /// Output time = clock time - origin.
  void set_time_origin(int64_t origin_us) { origin_us_ = origin_us; }

  bool gave_up() const { return gave_up_; }
  bool up() const { return up_; }
  const std::string& name() const { return name_; }
  SensorId sensor() const { return sensor_; }
  float rate_hz() const { return rate_hz_; }
  virtual bool has_mag() const { return false; }
  void close();

 protected:
  struct Outcome {
    bool ok = true;
    bool fatal = true;  ///< close and reopen (else: report and go on)
    SourceError code = SourceError::kIoError;
    std::string message;
    int64_t lost_us = 0;
    static Outcome fine() { return {}; }
    static Outcome fail(SourceError code, std::string message, bool fatal = true, int64_t lost_us = 0) {
      return {false, fatal, code, std::move(message), lost_us};
    }
  };
  virtual Outcome open_device() = 0;
  /// Reads what arrives within `timeout_us` (may sleep or poll that long) and
  /// hands samples to emit_imu / emit_baro with clock-time stamps.
  virtual Outcome read_some(int64_t timeout_us) = 0;
  virtual void close_device() = 0;

  /// An issue that does not stop the stream (a chip's notice).
  void report(SourceError code, const std::string& message) { issue(code, message); }
  void emit_imu(ImuSample s);
  void emit_baro(BaroSample b);
  /// Clock time of the latest sample emitted since the device was opened
  /// (its open time before the first).
  int64_t last_sample_clock_us() const { return last_progress_us_; }

  Clock& clock_;
  float rate_hz_ = 0.0f;  ///< set by open_device

 private:
  void issue(SourceError code, const std::string& message, int64_t lost_us = 0);
  void go_down(SourceError code, const std::string& message);
  bool try_open();
  int64_t adjust_time(int64_t clock_t_us);

  std::string name_;
  SensorId sensor_;
  StreamSettings settings_;
  Backoff backoff_;
  std::deque<SourceItem>* out_ = nullptr;
  bool up_ = false;
  bool gave_up_ = false;
  bool sample_since_open_ = false;
  bool time_adjust_reported_ = false;
  bool repeat_open_ = false;  ///< a non-fatal fault was reported and no sample came since
  SourceError repeat_code_ = SourceError::kIoError;
  int64_t retry_at_us_ = 0;
  int64_t last_progress_us_ = 0;
  int64_t origin_us_ = 0;
  bool any_sample_ = false;
  int64_t last_t_us_ = 0;  ///< output time of the last sample
};

}  // namespace kinema::source
