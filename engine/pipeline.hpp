// kinema — the streaming pipeline: the one object a caller feeds samples to
// and takes events from. It checks each sample (finite, in time order), finds
// gaps in each sensor's stream, runs the attitude filter, reports rest and
// motion, computes barometric altitude, and hands the fused state to the
// detectors riding on it.
//
// Time stamps may be any int64 within +-kMaxTimeStampUs (+-146,000 years: a
// wall clock, a counter that starts negative); beyond, a sample is refused
// as out of range, so that the difference of any two accepted stamps, and a
// stamp plus any window or hold-off a detector adds to it, fit in int64. A
// GAP's duration saturates at kMaxGapDurationUs.
//
// Core rules: all memory is inside the object (no heap), nothing throws, and
// the work per sample is bounded by the number of detectors (at most
// kMaxDetectors).
#pragma once
#include <cstddef>
#include <cstdint>

#include "engine/altitude.hpp"
#include "engine/attitude_filter.hpp"
#include "engine/config.hpp"
#include "engine/detector.hpp"
#include "engine/event.hpp"
#include "engine/event_queue.hpp"
#include "engine/samples.hpp"

namespace kinema {

/// The pipeline's own settings (stream checks, rates, altitude); the pipeline
/// stores these, the attitude filter stores its own.
struct PipelineStreamSettings {
  AltitudeSettings altitude;
  /// Nominal IMU rate, Hz: a positive finite rate, or 0 = measure it from
  /// the stream (as any value that is no rate: negative, NaN, infinite).
  /// A wrong one is relearnt (rate_relearn_gaps). Default 0.
  float imu_rate_hz = 0.0f;
  /// Rate assumed until the stream has shown its own, Hz: positive and
  /// finite (any other value is the default). Default 100.
  float fallback_rate_hz = 100.0f;
  /// A sample interval longer than this many nominal periods is a gap: above
  /// 1 plus the stream's jitter (at 1 or less every interval is one). Default 5.
  float gap_periods = 5.0f;
  /// This many "gaps" in a row, each within 10 % of the one before and all
  /// shorter than attitude_reset_gap_us, are the stream's own rate, not holes:
  /// the nominal rate (imu_rate_hz, or one learnt before) was wrong, and the
  /// rate is learnt afresh from them. A hole is a one-off; a device that
  /// keeps its time stamps steady at another rate than it was declared with
  /// (a log whose `# rate_hz:` is wrong) would otherwise be all gaps.
  /// 0 = never. Default 3.
  int rate_relearn_gaps = 3;
  /// A gap at least this long restarts the attitude from the next sample (the
  /// gyroscope bias is kept): integrating across it would be a guess, us.
  /// Default 1 s.
  int64_t attitude_reset_gap_us = 1000000;
  /// Nominal barometer interval used for its gap check until measured, us; a
  /// barometer interval longer than gap_periods of it is a gap. Default 1 s,
  /// so that a 1 Hz barometer needs no setting.
  int64_t baro_nominal_period_us = 1000000;
  /// Accelerometer magnitudes above this are implausible (sensor fault), m/s^2.
  /// Default 320 (about 32 g, beyond any consumer accelerometer range).
  float max_accel_mps2 = 320.0f;
  /// Gyroscope magnitudes above this are implausible, rad/s. Default 70 (4000 deg/s).
  float max_gyro_rps = 70.0f;
  /// Barometer readings outside [min, max] are implausible, hPa. Default 100..1200.
  float min_pressure_hpa = 100.0f;
  float max_pressure_hpa = 1200.0f;
  /// Emit REST and MOTION events (they come from the attitude filter's rest
  /// detection, so a build without KINEMA_WITH_ATTITUDE has none). Default true.
  bool emit_rest_motion = true;
};

struct PipelineSettings : PipelineStreamSettings {
#if KINEMA_WITH_ATTITUDE
  AttitudeFilterSettings attitude;
#endif
};

/// Counters for the END summary and for firmware diagnostics.
struct PipelineStats {
  uint64_t imu_samples = 0;   ///< accepted IMU samples
  uint64_t baro_samples = 0;  ///< accepted barometer samples
  uint64_t rejected = 0;      ///< samples refused (non-finite, out of range, out of order)
  uint64_t gaps = 0;
  uint64_t events = 0;        ///< events emitted (queued or delivered)
};

/// Time stamps further from 0 than this are refused (kOutOfRange), us: 2^62 - 1.
constexpr int64_t kMaxTimeStampUs = (int64_t{1} << 62) - 1;

/// Whether the pipeline takes an IMU sample by its values alone (its time is
/// checked against the stream's): finite, within max_accel_mps2 and
/// max_gyro_rps, and stamped within +-kMaxTimeStampUs. False sets `why`
/// (kNonFinite, kOutOfRange). A source that
/// transforms samples before the engine (drivers/source/resampled_source)
/// passes the ones it would refuse through untouched.
bool imu_sample_plausible(const ImuSample& s, const PipelineStreamSettings& settings, ErrorCode& why);

class Pipeline final : private EventSink {
 public:
  static constexpr size_t kMaxDetectors = 8;
  static constexpr size_t kQueueCapacity = KINEMA_EVENT_QUEUE_CAPACITY;
  using Callback = void (*)(const Event& e, void* context);

  explicit Pipeline(const PipelineSettings& settings = {});

  /// Adds a detector (not owned; must outlive the pipeline). False when full.
  bool add_detector(Detector* d);
  /// With a callback, events are delivered as they happen instead of queued.
  void set_callback(Callback cb, void* context);

  /// Feed one sample; false when it was refused (an ERROR event says why).
  bool push_imu(const ImuSample& s);
  bool push_baro(const BaroSample& s);

  /// Moves up to max_events queued events into out; returns how many.
  size_t poll(Event* out, size_t max_events);

  /// The stream has ended: detectors close their open episodes (their events
  /// are emitted at the last sample's time). Samples may follow; they start a
  /// new stream for the detectors.
  void finish();

  /// Forget everything but the settings and the gyroscope bias.
  void reset();

  // --- state -----------------------------------------------------------------
#if KINEMA_WITH_ATTITUDE
  const AttitudeFilter& attitude_filter() const { return filter_; }
  Quat attitude() const { return filter_.quaternion(); }
  bool at_rest() const { return filter_.at_rest(); }
  float imu_period_s() const { return filter_.sample_period_s(); }
#else
  /// Without the attitude filter the attitude is unknown: identity.
  Quat attitude() const { return Quat{}; }
  bool at_rest() const { return false; }
  float imu_period_s() const { return period_s_; }
#endif
  const ImuFrame& last_frame() const { return frame_; }
  /// The reaction to gravity in the device frame, m/s^2: the latest frame's,
  /// in the attitude of its accelerometer reading (what the detectors take out
  /// of it), or the reported attitude's before any sample was taken.
  Vec3 gravity_device_mps2() const;
  bool has_altitude() const { return baro_seen_; }
  float altitude_m() const { return altitude_m_; }
  float last_pressure_hpa() const { return last_pressure_hpa_; }
  /// The latest accepted stamp of any sensor (0 before the first).
  int64_t last_t_us() const { return last_t_us_; }
  const PipelineStats& stats() const { return stats_; }
  /// The settings it was built with (composed: each part is stored once).
  PipelineSettings settings() const;

 private:
  void emit(const Event& e) override;
  void emit_error(int64_t t_us, SensorId sensor, ErrorCode code);
  /// A GAP from the previous sample (previous_t_us) to this one (t_us),
  /// duration_us apart (saturated: see kMaxGapDurationUs).
  void emit_gap(int64_t t_us, SensorId sensor, int64_t previous_t_us, int64_t duration_us);
  void track_imu_rate(int64_t interval_us);
  /// Counts a gap towards rate_relearn_gaps; true when the rate was relearnt.
  bool gap_is_the_rate(int64_t interval_us);
  void touch_time(int64_t t_us);
  void set_imu_period(float dt_s);
  /// Runs the attitude filter (if built in) on the accepted sample; fills the
  /// frame's attitude fields.
  void fuse(const ImuSample& s, const Vec3* mag_ut, float dt_s);
  void emit_rest_motion(int64_t t_us);

  PipelineStreamSettings settings_;
#if KINEMA_WITH_ATTITUDE
  AttitudeFilter filter_;
#else
  float period_s_ = 0.01f;  ///< nominal IMU period (the filter's, in a build with it)
#endif
  EventQueue<kQueueCapacity> queue_;
  Callback callback_ = nullptr;
  void* callback_context_ = nullptr;
  Detector* detectors_[kMaxDetectors] = {};
  size_t detector_count_ = 0;

  ImuFrame frame_;
  ImuSample last_imu_;
  bool imu_seen_ = false;
  bool rate_known_ = false;
  float mean_interval_us_ = 0.0f;  ///< running mean of regular IMU intervals
  int steady_gaps_ = 0;            ///< gaps in a row of about the same length
  int64_t last_gap_us_ = 0;        ///< the latest of them
  bool rest_reported_ = false;
  int64_t t_emit_us_ = 0;          ///< time of the sample being processed
  int64_t last_t_us_ = 0;          ///< latest accepted sample of any sensor (0 before the first)
  bool time_seen_ = false;         ///< a sample was accepted: last_t_us_ is its stream's
  int64_t last_emit_us_ = 0;       ///< latest t_emit of any event emitted (queue overflow's time)

  bool baro_seen_ = false;
  int64_t last_baro_t_us_ = 0;
  float baro_interval_us_ = 0.0f;
  float altitude_m_ = 0.0f;
  float last_pressure_hpa_ = 0.0f;

  PipelineStats stats_;
};

}  // namespace kinema
