// kinema — the one sample-source interface: what `kinema events`, `kinema
// pedometer` and the evaluations read, whether the samples come from a
// labelled log or from a sensor on this machine (Linux IIO, i2c-dev registers).
//
// A source hands out items in order: IMU samples, barometer samples and
// issues. Each sensor's time stamps strictly increase (int64 us, the source's
// own time base; for devices: CLOCK_MONOTONIC minus the moment the source was
// opened). Issues are what the CLI writes as ERROR events: the sensor, a code
// and a message (and for log rows the line). A hole in a stream is not an
// item of its own: after a loss (FIFO overflow, a device that went away) the
// next sample carries its true time, so the engine's own gap check reports
// the GAP exactly as it does for a recording; the issue says why, and
// `lost_us` how long the hole is when the source knows it.
//
// Host side (drivers/): nothing throws out of this interface.
#pragma once
#include <cstdint>
#include <string>

#include "engine/event.hpp"
#include "engine/samples.hpp"

namespace kinema::source {

/// Why a source reports an issue. Names (source_error_name) are the `code`
/// field of the ERROR event: a CLI contract.
enum class SourceError : uint8_t {
  kMalformedRow,  ///< "malformed_row": a log row the reader skipped
  kIoError,       ///< "io_error": a read or write failed (EIO, NACK, short read)
  kDeviceLost,    ///< "device_lost": the device node or sysfs entry went away
  kFifoOverflow,  ///< "fifo_overflow": the sensor's FIFO overflowed; it was reset
  kStalled,       ///< "stalled": the sensor stopped producing samples
  kBadData,       ///< "bad_data": data that cannot be right (misaligned FIFO, skipped reading)
  kConfig,        ///< "config": the device refused its configuration / not identified
  kTimeAdjusted,  ///< "time_adjusted": a time stamp not after the last one was moved forward
  kGaveUp,        ///< "gave_up": retries exhausted; the stream ends
};
const char* source_error_name(SourceError e);

struct SourceIssue {
  int64_t t_us = 0;  ///< the sensor's last sample time (0 before the first)
  SensorId sensor = SensorId::kImu;
  SourceError code = SourceError::kIoError;
  uint64_t line = 0;     ///< log line for kMalformedRow, else 0
  int64_t lost_us = 0;   ///< length of the hole when known, else 0
  std::string message;   ///< human-readable, with the device name
};

struct SourceItem {
  enum class Kind : uint8_t { kImu, kBaro, kIssue };
  Kind kind = Kind::kImu;
  ImuSample imu;      ///< valid for kImu
  BaroSample baro;    ///< valid for kBaro
  SourceIssue issue;  ///< valid for kIssue
  int64_t t_us() const {
    return kind == Kind::kImu ? imu.t_us : kind == Kind::kBaro ? baro.t_us : issue.t_us;
  }
};

/// Whether a nominal IMU rate (log metadata) agrees with the samples: the
/// mean of kIntervals intervals after the first kSkipped against it. A rate
/// off by more than kMismatch either way is wrong, not jitter (phones drift
/// by a few %; the mean, as some deliver in bursts: an Oxford Samsung file's
/// median interval reads 300 Hz, its mean 225, nominal 200); the first ones
/// skipped, as phones log them at another rate (Oxford's Pixel files: 10 at
/// 50 Hz, then 200 Hz).
class NominalRateCheck {
 public:
  static constexpr int kSkipped = 16;
  static constexpr int kIntervals = 256;
  static constexpr float kMismatch = 1.5f;
  /// nominal_hz <= 0: nothing to check.
  explicit NominalRateCheck(float nominal_hz) : nominal_hz_(nominal_hz) {}
  /// One interval between IMU samples; true once, when the judgement is made.
  bool add(int64_t interval_us);
  bool wrong() const { return wrong_; }
  /// The mean interval's rate, Hz, once judged.
  double measured_hz() const { return measured_hz_; }

 private:
  float nominal_hz_;
  int64_t sum_us_ = 0;
  int n_ = 0;
  bool wrong_ = false;
  double measured_hz_ = 0.0;
};

/// Counters every source keeps, for END and for tests.
struct SourceStats {
  uint64_t imu_samples = 0;
  uint64_t baro_samples = 0;
  uint64_t issues = 0;
  uint64_t skipped = 0;  ///< log rows skipped as malformed (logs only)
  /// Counts one item handed out.
  void count(const SourceItem& item) {
    if (item.kind == SourceItem::Kind::kImu) ++imu_samples;
    if (item.kind == SourceItem::Kind::kBaro) ++baro_samples;
    if (item.kind == SourceItem::Kind::kIssue) ++issues;
  }
};

class SampleSource {
 public:
  virtual ~SampleSource() = default;
  /// The next item; false at the end of the stream (end of file, stop
  /// requested, or every device gave up: then error() says why).
  virtual bool next(SourceItem& item) = 0;
  /// Ask a blocking next() to return false soon (safe from a signal handler:
  /// implementations only set an atomic flag).
  virtual void request_stop() = 0;
  /// For messages: the file name or the device specs.
  virtual std::string name() const = 0;
  /// Why the stream ended early; empty for a normal end.
  virtual std::string error() const = 0;
  /// Nominal IMU rate, Hz, when the source knows it (log metadata, the rate a
  /// device was configured to); 0 when unknown.
  virtual float imu_rate_hz() const = 0;
  /// Whether samples can carry a magnetometer reading.
  virtual bool has_mag() const = 0;
  virtual const SourceStats& stats() const = 0;
};

}  // namespace kinema::source
