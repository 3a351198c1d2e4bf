#include "engine/pipeline.hpp"

#include <cmath>

#include "engine/attitude.hpp"
#include "engine/positive_finite.hpp"

namespace kinema {
namespace {

constexpr float kMicrosPerSecond = 1e6f;
/// Weight of a new interval in the running mean of the sampling interval.
constexpr float kIntervalMeanWeight = 0.01f;
/// Relative change of the measured rate that re-tunes the filter coefficients.
constexpr float kRateRetuneFraction = 0.1f;
/// Barometers run slowly and often irregularly: learn their interval faster.
constexpr float kBaroIntervalMeanWeight = 0.1f;

/// Microseconds as float through int32: the Cortex-M4F converts int32 in
/// hardware but int64 through a libgcc routine. Intervals beyond 35 minutes
/// are gaps whatever their exact length.
float us_to_float(int64_t us) {
  constexpr int64_t kMax = 2147483647;
  return static_cast<float>(static_cast<int32_t>(us > kMax ? kMax : (us < -kMax ? -kMax : us)));
}

bool time_stamp_plausible(int64_t t_us) { return t_us >= -kMaxTimeStampUs && t_us <= kMaxTimeStampUs; }

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

bool imu_sample_plausible(const ImuSample& s, const PipelineStreamSettings& settings, ErrorCode& why) {
  if (!finite(s.accel_mps2) || (s.has_gyro && !finite(s.gyro_rps))) {
    why = ErrorCode::kNonFinite;
    return false;
  }
  if (s.accel_mps2.norm_sq() > settings.max_accel_mps2 * settings.max_accel_mps2 ||
      (s.has_gyro && s.gyro_rps.norm_sq() > settings.max_gyro_rps * settings.max_gyro_rps) ||
      !time_stamp_plausible(s.t_us)) {
    why = ErrorCode::kOutOfRange;
    return false;
  }
  return true;
}

Pipeline::Pipeline(const PipelineSettings& settings)
    : settings_(settings)
#if KINEMA_WITH_ATTITUDE
      , filter_(settings.attitude)
#endif
{
  // Values that are no rate or no pressure (PipelineStreamSettings,
  // AltitudeSettings): an infinite rate would make the nominal interval 0 us
  // (every interval a gap), a fallback rate of 0 the first period infinite,
  // a reference that is not a positive pressure every altitude NaN.
  if (!positive_finite(settings_.imu_rate_hz)) settings_.imu_rate_hz = 0.0f;
  if (!positive_finite(settings_.fallback_rate_hz)) {
    settings_.fallback_rate_hz = PipelineStreamSettings{}.fallback_rate_hz;
  }
  if (!positive_finite(settings_.altitude.reference_pressure_hpa)) {
    settings_.altitude.reference_pressure_hpa = kStandardSeaLevelPressure_hpa;
  }
  const float rate_hz = settings_.imu_rate_hz > 0.0f ? settings_.imu_rate_hz : settings_.fallback_rate_hz;
  rate_known_ = settings_.imu_rate_hz > 0.0f;
  set_imu_period(1.0f / rate_hz);
  mean_interval_us_ = kMicrosPerSecond / rate_hz;
  baro_interval_us_ = us_to_float(settings_.baro_nominal_period_us);
}

PipelineSettings Pipeline::settings() const {
  PipelineSettings s;
  static_cast<PipelineStreamSettings&>(s) = settings_;
#if KINEMA_WITH_ATTITUDE
  s.attitude = filter_.settings();
#endif
  return s;
}

void Pipeline::set_imu_period(float dt_s) {
#if KINEMA_WITH_ATTITUDE
  filter_.set_sample_period(dt_s);
#else
  if (dt_s > 0.0f) period_s_ = dt_s;  // as AttitudeFilter::set_sample_period
#endif
}

bool Pipeline::add_detector(Detector* d) {
  if (d == nullptr || detector_count_ == kMaxDetectors) return false;
  detectors_[detector_count_++] = d;
  return true;
}

void Pipeline::set_callback(Callback cb, void* context) {
  callback_ = cb;
  callback_context_ = context;
}

void Pipeline::emit(const Event& e) {
  if (stats_.events == 0 || e.t_emit_us > last_emit_us_) last_emit_us_ = e.t_emit_us;
  ++stats_.events;
  if (callback_ != nullptr) {
    callback_(e, callback_context_);
  } else {
    queue_.push(e);
  }
}

void Pipeline::emit_error(int64_t t_us, SensorId sensor, ErrorCode code) {
  ++stats_.rejected;
  Event e;
  e.cls = EventClass::kError;
  e.t_us = t_us;
  // A refused sample is not processed, so its error is emitted "now": at the
  // latest accepted time, keeping t_emit monotonic.
  e.t_emit_us = time_seen_ && last_t_us_ > t_us ? last_t_us_ : t_us;
  e.error = ErrorPayload{sensor, code, 1};
  emit(e);
}

void Pipeline::emit_gap(int64_t t_us, SensorId sensor, int64_t previous_t_us, int64_t duration_us) {
  ++stats_.gaps;
  Event e;
  e.cls = EventClass::kGap;
  e.t_us = previous_t_us;  // the hole began after the previous sample
  e.t_emit_us = t_us;
  e.gap = GapPayload{sensor, duration_us < kMaxGapDurationUs ? duration_us : kMaxGapDurationUs};
  emit(e);
  for (size_t i = 0; i < detector_count_; ++i) detectors_[i]->on_gap(t_us);
}

void Pipeline::touch_time(int64_t t_us) {
  t_emit_us_ = t_us;
  // The first stamp sets it whatever its sign (a time base may be negative).
  if (!time_seen_ || t_us > last_t_us_) last_t_us_ = t_us;
  time_seen_ = true;
}

bool Pipeline::gap_is_the_rate(int64_t interval_us) {
  if (settings_.rate_relearn_gaps <= 0 || interval_us >= settings_.attitude_reset_gap_us) {
    steady_gaps_ = 0;
    return false;
  }
  const float spread_us = std::fabs(us_to_float(interval_us - last_gap_us_));
  const bool like_the_last = steady_gaps_ > 0 && spread_us <= kRateRetuneFraction * us_to_float(last_gap_us_);
  steady_gaps_ = like_the_last ? steady_gaps_ + 1 : 1;
  last_gap_us_ = interval_us;
  if (steady_gaps_ < settings_.rate_relearn_gaps) return false;
  // The gaps before this one were reported as such; from here on the rate is
  // the stream's (track_imu_rate takes the first interval after !rate_known_).
  rate_known_ = false;
  steady_gaps_ = 0;
  return true;
}

void Pipeline::track_imu_rate(int64_t interval_us) {
  const float interval = us_to_float(interval_us);
  if (!rate_known_) {
    // The first interval tells the rate; tune the filters to it at once.
    mean_interval_us_ = interval;
    rate_known_ = true;
    set_imu_period(interval / kMicrosPerSecond);
    return;
  }
  mean_interval_us_ += kIntervalMeanWeight * (interval - mean_interval_us_);
  const float tuned_us = imu_period_s() * kMicrosPerSecond;
  if (std::fabs(mean_interval_us_ - tuned_us) > kRateRetuneFraction * tuned_us)
    set_imu_period(mean_interval_us_ / kMicrosPerSecond);
}

bool Pipeline::push_imu(const ImuSample& s) {
  ErrorCode why = ErrorCode::kNonFinite;
  if (!imu_sample_plausible(s, settings_, why)) {
    emit_error(s.t_us, SensorId::kImu, why);
    return false;
  }
  if (imu_seen_ && s.t_us <= last_imu_.t_us) {
    emit_error(s.t_us, SensorId::kImu, ErrorCode::kTimeBackwards);
    return false;
  }
  touch_time(s.t_us);
  const bool mag_ok = s.has_mag && finite(s.mag_ut);
  if (s.has_mag && !mag_ok) emit_error(s.t_us, SensorId::kMag, ErrorCode::kNonFinite);

  float dt_s = imu_period_s();
  if (imu_seen_) {
    const int64_t interval_us = s.t_us - last_imu_.t_us;
    const float gap_limit_us = settings_.gap_periods * mean_interval_us_;
    // Until the stream has shown its rate, the limit rests on the fallback
    // guess: a stream slower than it would be all gaps and never teach its
    // rate. The first interval teaches it unless it is a hole at any rate.
    const bool learning_rate = !rate_known_ && interval_us < settings_.attitude_reset_gap_us;
    if (!learning_rate && us_to_float(interval_us) > gap_limit_us && !gap_is_the_rate(interval_us)) {
      emit_gap(s.t_us, SensorId::kImu, last_imu_.t_us, interval_us);
      // The motion inside the hole is unknown: integrate one nominal period,
      // and after a long hole start the attitude afresh from this sample.
#if KINEMA_WITH_ATTITUDE
      if (interval_us >= settings_.attitude_reset_gap_us) filter_.reset(true);
#endif
    } else {
      steady_gaps_ = 0;
      track_imu_rate(interval_us);
      dt_s = us_to_float(interval_us) / kMicrosPerSecond;
    }
  }

  fuse(s, mag_ok ? &s.mag_ut : nullptr, dt_s);
  last_imu_ = s;
  imu_seen_ = true;
  ++stats_.imu_samples;
  frame_.sample = &last_imu_;
  frame_.dt_s = dt_s;
  emit_rest_motion(s.t_us);
  for (size_t i = 0; i < detector_count_; ++i) detectors_[i]->on_imu(frame_, *this);
  return true;
}

#if KINEMA_WITH_ATTITUDE
void Pipeline::fuse(const ImuSample& s, const Vec3* mag_ut, float dt_s) {
  if (s.has_gyro) {
    filter_.update(s.gyro_rps, s.accel_mps2, mag_ut, dt_s);
  } else {
    filter_.update_without_gyro(s.accel_mps2, mag_ut, dt_s);
  }
  // The attitude reported is the one at the stamp; gravity is taken out of
  // the accelerometer in the attitude its reading was taken in, which lags
  // the stamp like the gyroscope's (AttitudeFilter::quaternion_at_sample).
  frame_.attitude = filter_.quaternion();
  const Quat at_sample = filter_.quaternion_at_sample();
  frame_.gravity_device_mps2 = gravity_in_device(at_sample);
  frame_.linear_accel_world_mps2 = linear_accel_world(at_sample, s.accel_mps2);
  frame_.at_rest = filter_.at_rest();
  frame_.fused = s.has_gyro;
}

void Pipeline::emit_rest_motion(int64_t t_us) {
  if (!settings_.emit_rest_motion || frame_.at_rest == rest_reported_) return;
  rest_reported_ = frame_.at_rest;
  Event e;
  e.cls = frame_.at_rest ? EventClass::kRest : EventClass::kMotion;
  // Rest is declared after a still period; it began at the period's first
  // sample, whose own interval the still time also counts.
  const float still_s = filter_.still_time_s() - filter_.sample_period_s();
  const int64_t still_us = static_cast<int32_t>(still_s * kMicrosPerSecond);
  e.t_us = frame_.at_rest ? t_us - still_us : t_us;
  e.t_emit_us = t_us;
  emit(e);
}
#else
// No attitude filter: the frame keeps the identity attitude and zero linear
// acceleration, and says "not fused", so detectors take their
// accelerometer-only path (the gyroscope, if any, is not used).
void Pipeline::fuse(const ImuSample& /*s*/, const Vec3* /*mag_ut*/, float /*dt_s*/) { frame_.fused = false; }
void Pipeline::emit_rest_motion(int64_t /*t_us*/) {}
#endif

bool Pipeline::push_baro(const BaroSample& s) {
  if (!std::isfinite(s.pressure_hpa)) {
    emit_error(s.t_us, SensorId::kBaro, ErrorCode::kNonFinite);
    return false;
  }
  if (s.pressure_hpa < settings_.min_pressure_hpa || s.pressure_hpa > settings_.max_pressure_hpa ||
      !time_stamp_plausible(s.t_us)) {
    emit_error(s.t_us, SensorId::kBaro, ErrorCode::kOutOfRange);
    return false;
  }
  if (baro_seen_ && s.t_us <= last_baro_t_us_) {
    emit_error(s.t_us, SensorId::kBaro, ErrorCode::kTimeBackwards);
    return false;
  }
  touch_time(s.t_us);
  if (baro_seen_) {
    const int64_t interval_us = s.t_us - last_baro_t_us_;
    if (us_to_float(interval_us) > settings_.gap_periods * baro_interval_us_) {
      emit_gap(s.t_us, SensorId::kBaro, last_baro_t_us_, interval_us);
    } else {
      baro_interval_us_ +=
          kBaroIntervalMeanWeight * (us_to_float(interval_us) - baro_interval_us_);
    }
  }
  last_baro_t_us_ = s.t_us;
  baro_seen_ = true;
  last_pressure_hpa_ = s.pressure_hpa;
  altitude_m_ = pressure_altitude_m(s.pressure_hpa, settings_.altitude);
  ++stats_.baro_samples;
  for (size_t i = 0; i < detector_count_; ++i) detectors_[i]->on_baro(s, altitude_m_, *this);
  return true;
}

Vec3 Pipeline::gravity_device_mps2() const {
#if KINEMA_WITH_ATTITUDE
  if (frame_.sample != nullptr) return frame_.gravity_device_mps2;
#endif
  return gravity_in_device(attitude());
}

size_t Pipeline::poll(Event* out, size_t max_events) {
  // An overflow is reported at the newest emission's time: the last accepted
  // sample's, or a refused sample's when none was accepted (pipeline_fuzz:
  // every stamp out of range, the overflow's ERROR came at t = 0, after them).
  return queue_.drain(out, max_events, stats_.events > 0 ? last_emit_us_ : last_t_us_);
}

void Pipeline::finish() {
  t_emit_us_ = last_t_us_;
  for (size_t i = 0; i < detector_count_; ++i) detectors_[i]->on_end(last_t_us_, *this);
}

void Pipeline::reset() {
#if KINEMA_WITH_ATTITUDE
  filter_.reset(true);
#endif
  queue_.clear();
  for (size_t i = 0; i < detector_count_; ++i) detectors_[i]->reset();
  imu_seen_ = false;
  steady_gaps_ = 0;
  baro_seen_ = false;
  rest_reported_ = false;
  last_t_us_ = 0;
  time_seen_ = false;
  stats_ = PipelineStats{};
  frame_ = ImuFrame{};
  last_emit_us_ = 0;
}

}  // namespace kinema
