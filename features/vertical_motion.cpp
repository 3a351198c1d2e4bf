#include "features/vertical_motion.hpp"

#include <cmath>

#include "engine/altitude.hpp"

namespace kinema {
namespace {

constexpr float kSecondsPerMicro = 1e-6f;
constexpr float kMillisPerMetre = 1e3f;
constexpr float kMaxSpeedMmps = 32767.0f;  // VerticalPayload::vertical_speed_mmps is 16 bits
/// A change of the sample interval by more than this fraction re-tunes the low-passes.
constexpr float kRetuneFraction = 0.1f;
/// Reference pressure for turning the barometer noise into metres (the
/// formula's slope changes by a few per cent over inhabited altitudes).
constexpr float kNoiseReferencePressure_hpa = 1000.0f;
/// Longest prediction step, s: a longer hole is a gap and restarts the filter.
constexpr float kMaxPredictStep_s = 1.0f;
/// The stop's hysteresis is at least this many standard deviations of the
/// difference of two smoothed readings' noise.
constexpr float kStopNoiseSigmas = 3.0f;
/// Longest interval between readings taken as the barometer's period, s
/// (the slowest rate of issue 12, 1 Hz, with a reading lost).
constexpr float kMaxBaroPeriod_s = 2.0f;
/// The readings are counted up to this (only the first few matter).
constexpr uint32_t kReadingsCountMax = 1000;
/// Gain of the running mean of the barometer's period (about ten readings).
constexpr float kPeriodGain = 0.1f;

float seconds_between(int64_t later_us, int64_t earlier_us) {
  return static_cast<float>(later_us - earlier_us) * kSecondsPerMicro;
}

}  // namespace

VerticalMotion::VerticalMotion(const VerticalMotionSettings& settings) : settings_(settings) {
  slot_s_ = settings_.floor_window_s / static_cast<float>(kSlotsPerWindow);
  const float sigma_m = pressure_altitude_m(kNoiseReferencePressure_hpa) -
                        pressure_altitude_m(kNoiseReferencePressure_hpa + settings_.baro_noise_hpa);
  baro_var_m2_ = sigma_m * sigma_m;
  reset();
}

void VerticalMotion::reset() {
  initialised_ = false;
  h_m_ = v_mps_ = 0.0f;
  p_hh_ = p_hv_ = p_vv_ = 0.0f;
  last_pressure_hpa_ = 0.0f;
  last_accepted_us_ = 0;
  accel_offset_.reset();
  magnitude_lp_.reset();
  motion_sq_.reset();
  speed_lp_.reset();
  lp_dt_s_ = speed_dt_s_ = 0.0f;
  motion_sq_mps4_ = 0.0f;
  imu_seen_ = false;
  clock_started_ = false;
  state_ = VerticalState::kLevel;
  via_ = pending_via_ = VerticalVia::kUnknown;
  candidate_dir_ = 0;
  motion_sum_ = motion_time_s_ = 0.0f;
  holding_ = slow_ = outlier_ = confirming_ = false;
  last_move_dir_ = 0;
  level_lp_started_ = false;
  level_h_m_ = 0.0f;
  floors_ = 0;
  owed_floors_ = 0;
  vertical_emitted_ = floor_emitted_ = false;
  baro_lp_us_ = 0;
  baro_lp_.reset();
  history_head_ = -1;
  baro_period_s_ = 0.0f;
  baro_lp_n_ = 0;
  stop_ref_m_ = stop_baro_sum_m_ = 0.0f;
  stop_ref_us_ = 0;
  stop_baro_count_ = 0;
  update_period_terms();
}

void VerticalMotion::on_gap(int64_t /*t_us*/) {
  // Keep the altitude (the barometer re-anchors it) but not the speed, which
  // the hole made unknown; the state machine starts afresh.
  // (and the floors counted before it, owed ones too)
  const int32_t floors = floors_, owed = owed_floors_;
  const float h_m = h_m_;
  const bool had = initialised_, vertical_emitted = vertical_emitted_, floor_emitted = floor_emitted_;
  reset();
  floors_ = floors;
  owed_floors_ = owed;
  vertical_emitted_ = vertical_emitted;  // (and the time order)
  floor_emitted_ = floor_emitted;
  if (had) h_m_ = h_m;
}

void VerticalMotion::on_imu(const ImuFrame& frame, EventSink& sink) {
  if (frame.sample == nullptr) return;
  update_imu(frame, sink);
  if (owed_floors_ != 0) pay_floors(frame.sample->t_us, sink);
}

void VerticalMotion::update_imu(const ImuFrame& frame, EventSink& sink) {
  const float dt_s = frame.dt_s;
  if (!(dt_s > 0.0f)) return;
  if (std::fabs(dt_s - lp_dt_s_) > kRetuneFraction * lp_dt_s_) {
    accel_offset_.configure(settings_.accel_offset_tau_s, dt_s);
    magnitude_lp_.configure(settings_.motion_highpass_tau_s, dt_s);
    motion_sq_.configure(settings_.motion_tau_s, dt_s);
    lp_dt_s_ = dt_s;
  }
  imu_seen_ = true;
  // Body motion: how much |a| wanders about its slow level (steps, arm swing).
  const float magnitude = frame.sample->accel_mps2.norm();
  const float wander = magnitude - magnitude_lp_.update(magnitude);
  motion_sq_mps4_ = motion_sq_.update(wander * wander);  // its root only where it is used
  if (!initialised_) return;

  // Predict [h, v] with the vertical acceleration as input; its noise density
  // grows with the body motion. Without a gyroscope the attitude cannot tell
  // tilt from acceleration, so the vertical acceleration is unknown: the
  // filter then assumes none, with the noise of a random acceleration.
  float a_up = 0.0f;
  float q = settings_.unfused_accel_noise_mps2 * settings_.unfused_accel_noise_mps2;
  if (frame.fused) {
    const float raw_up = frame.linear_accel_world_mps2.z;
    // The offset starts as the running mean (a clip may start mid-step,
    // where one sample is no level), then smooths over accel_offset_tau_s.
    a_up = raw_up - accel_offset_.update(raw_up);
    // The sensor's noise and the body's motion are independent: their
    // variances add.
    const float per_motion = settings_.accel_noise_per_motion;
    q = settings_.accel_noise_mps2 * settings_.accel_noise_mps2 + per_motion * per_motion * motion_sq_mps4_;
  }
  // A slow barometer's readings must correct more of the model's error.
  q *= noise_scale_;
  const float dt2 = dt_s * dt_s;
  h_m_ += v_mps_ * dt_s + 0.5f * a_up * dt2;
  v_mps_ += a_up * dt_s;
  p_hh_ += dt_s * (2.0f * p_hv_ + dt_s * p_vv_) + q * dt2 * dt_s / 3.0f;
  p_hv_ += dt_s * p_vv_ + q * dt2 * 0.5f;
  p_vv_ += q * dt_s;
  update_state(frame.sample->t_us, sink);
}

void VerticalMotion::on_baro(const BaroSample& sample, float altitude_m, EventSink& sink) {
  update_baro(sample, altitude_m, sink);
  if (owed_floors_ != 0) pay_floors(sample.t_us, sink);
}

void VerticalMotion::update_baro(const BaroSample& sample, float altitude_m, EventSink& sink) {
  if (!std::isfinite(altitude_m)) return;
  // (a reading may come at any time stamp, t = 0 too: "none yet" is the
  // flag, never a time)
  const bool had_reading = initialised_;
  if (initialised_ && sample.pressure_hpa == last_pressure_hpa_ &&
      seconds_between(sample.t_us, last_accepted_us_) < settings_.repeat_accept_s) {
    return;  // a held value, not a new reading
  }
  if (!initialised_) {
    initialised_ = true;
    h_m_ = altitude_m;
    v_mps_ = 0.0f;
    p_hh_ = baro_var_m2_;
    p_hv_ = 0.0f;
    // The first reading says nothing of the speed: a clip may start in a
    // riding lift or on the stairs.
    p_vv_ = settings_.initial_speed_sd_mps * settings_.initial_speed_sd_mps;
    floor_ref_m_ = altitude_m;
    start_us_ = sample.t_us;
    start_h0_m_ = altitude_m;
    fit_n_ = fit_t_ = fit_tt_ = fit_h_ = fit_th_ = 0.0f;
  } else if (!imu_seen_) {
    // No inertial input: predict with zero acceleration from the last reading.
    const float dt_s = std::fmin(seconds_between(sample.t_us, last_accepted_us_), kMaxPredictStep_s);
    const float q = settings_.accel_noise_mps2 * settings_.accel_noise_mps2 * noise_scale_;
    h_m_ += v_mps_ * dt_s;
    p_hh_ += dt_s * (2.0f * p_hv_ + dt_s * p_vv_) + q * dt_s * dt_s * dt_s / 3.0f;
    p_hv_ += dt_s * p_vv_ + q * dt_s * dt_s * 0.5f;
    p_vv_ += q * dt_s;
  }
  if (had_reading) {
    // The barometer's period, from the accepted readings' intervals (a
    // longer hole is a gap or a lost reading, not the rate).
    const float interval_s = seconds_between(sample.t_us, last_accepted_us_);
    if (interval_s > 0.0f && interval_s <= kMaxBaroPeriod_s) {
      baro_period_s_ = baro_period_s_ > 0.0f ? baro_period_s_ + kPeriodGain * (interval_s - baro_period_s_)
                                             : interval_s;
      if (std::fabs(baro_period_s_ - terms_period_s_) > kRetuneFraction * terms_period_s_) update_period_terms();
    }
  }
  last_pressure_hpa_ = sample.pressure_hpa;
  last_accepted_us_ = sample.t_us;
  // The first start_fit_s of readings, for a line through them: where a
  // move already under way at the first reading started from.
  const float since_start_s = seconds_between(sample.t_us, start_us_);
  if (since_start_s <= settings_.start_fit_s) {
    const float dh_m = altitude_m - start_h0_m_;
    fit_n_ += 1.0f;
    fit_t_ += since_start_s;
    fit_tt_ += since_start_s * since_start_s;
    fit_h_ += dh_m;
    fit_th_ += since_start_s * dh_m;
  }
  // Correct with the barometric altitude. A reading far outside what the
  // filter and the barometer's noise allow is a pressure transient (a door,
  // a gust, a hand over the port), not a climb: no lift moves metres in a
  // tenth of a second. Readings that stay out for outlier_reset_s are the
  // new truth (a jump the filter missed): the filter re-anchors there.
  float innovation = altitude_m - h_m_;
  float s = p_hh_ + baro_var_m2_;
  const float gate = settings_.outlier_gate_sigma;
  if (innovation * innovation > gate * gate * s) {
    if (!outlier_) {
      outlier_ = true;
      outlier_since_us_ = sample.t_us;
    }
    const float out_s = seconds_between(sample.t_us, outlier_since_us_);
    if (out_s < settings_.outlier_reset_s) return;
    // The jump is the new truth: a speed the filter did not follow (a lift
    // starting without a gyroscope, its ramp beyond the random acceleration
    // allowed, seen by a slow barometer) moved it there since the readings
    // left the gate. That speed, innovation / out_s, enters the covariance
    // as one direction (h = v t), so the correction takes up the speed too
    // and not only the altitude.
    const float speed_mps = innovation / out_s;
    p_hh_ += innovation * innovation;
    p_hv_ += innovation * speed_mps;
    p_vv_ += speed_mps * speed_mps;
    s = p_hh_ + baro_var_m2_;
  }
  outlier_ = false;
  // The readings smoothed over level_altitude_tau_s: the level's altitude
  // as reported.
  // (dt / (tau + dt): the backward-Euler gain, close to 1 - exp(-dt / tau)
  // without an exponential per reading)
  // It starts as the running mean of the readings (the first one alone:
  // gain 1, whatever its interval): a first reading alone carries their
  // whole noise.
  const float lp_dt_s = baro_lp_n_ > 0 ? seconds_between(sample.t_us, baro_lp_us_) : 0.0f;
  if (baro_lp_n_ < kReadingsCountMax) ++baro_lp_n_;
  baro_lp_.update(altitude_m, lp_dt_s / (settings_.level_altitude_tau_s + lp_dt_s));
  record_reading(sample.t_us, altitude_m);
  baro_lp_us_ = sample.t_us;
  if (holding_) {
    hold_baro_sum_m_ += altitude_m;
    ++hold_baro_count_;
  }
  if (state_ != VerticalState::kLevel) {
    stop_baro_sum_m_ += altitude_m;
    ++stop_baro_count_;
  }
  const float k_h = p_hh_ / s, k_v = p_hv_ / s;
  h_m_ += k_h * innovation;
  v_mps_ += k_v * innovation;
  p_vv_ -= k_v * p_hv_;
  p_hv_ -= k_v * p_hh_;
  p_hh_ -= k_h * p_hh_;
  if (!imu_seen_) update_state(sample.t_us, sink);
}

bool VerticalMotion::start_fit_ok() const {
  // A line's value at the edge of n evenly spread readings has a variance
  // of about 4 sigma^2 / n; it must be well inside the change that confirms
  // a move (a quarter of it), or a noisy start would itself look like one.
  const float quarter_m = 0.25f * settings_.confirm_change_m;
  return fit_n_ * quarter_m * quarter_m >= 4.0f * baro_var_m2_;
}

float VerticalMotion::start_altitude_m() const {
  // Least-squares line h = a + b t over the first readings, at t = 0.
  const float det = fit_n_ * fit_tt_ - fit_t_ * fit_t_;
  if (!(fit_n_ > 0.0f)) return h_m_;
  if (!(det > 0.0f)) return start_h0_m_ + fit_h_ / fit_n_;
  return start_h0_m_ + (fit_h_ * fit_tt_ - fit_t_ * fit_th_) / det;
}

VerticalVia VerticalMotion::classify() const {
  const float elapsed_s = seconds_between(last_t_us_, candidate_t_us_);
  if (!(elapsed_s > 0.0f) || !imu_seen_) return VerticalVia::kUnknown;
  // From the filter's altitude at the onset (not the level before it, which
  // the speed left a little earlier): a late onset must not make a climb fast.
  const float mean_rate_mps = std::fabs(h_m_ - onset_h_m_) / elapsed_s;
  const float mean_motion = motion_time_s_ > 0.0f ? motion_sum_ / motion_time_s_ : 0.0f;
  // Faster than people climb by more than the readings' noise over that
  // time (at 1 Hz a few seconds of a brisk flight read as a lift's rate).
  if (mean_rate_mps > settings_.stairs_max_speed_mps + stop_noise_m_ / elapsed_s) return VerticalVia::kElevator;
  return mean_motion >= settings_.stairs_min_motion_mps2 ? VerticalVia::kStairs : VerticalVia::kElevator;
}

void VerticalMotion::emit_vertical(EventSink& sink, int64_t t_us, int64_t t_emit_us, float altitude_m) {
  // In time order: a stop dated where the readings last went on can lie
  // before a change of means reported since (pipeline_fuzz: a move whose
  // readings never went on after its start); the level then begins at that
  // report.
  if (vertical_emitted_ && t_us < last_vertical_t_us_) t_us = last_vertical_t_us_;
  vertical_emitted_ = true;
  last_vertical_t_us_ = t_us;
  Event e;
  e.cls = EventClass::kVertical;
  e.t_us = t_us;
  e.t_emit_us = t_emit_us;
  const float mmps = std::fmax(-kMaxSpeedMmps, std::fmin(kMaxSpeedMmps, v_mps_ * kMillisPerMetre));
  e.vertical = VerticalPayload{state_, via_, static_cast<int16_t>(mmps), altitude_m};
  sink.emit(e);
}

void VerticalMotion::start_move(int64_t t_us, EventSink& sink) {
  // A move under way at the first reading started there, at the altitude
  // the first readings' line puts it (when they are enough to place it).
  if (candidate_from_start_ && start_fit_ok()) {
    candidate_t_us_ = start_us_;
    candidate_h_m_ = onset_h_m_ = report_h_m_ = start_altitude_m();
  }
  state_ = candidate_dir_ > 0 ? VerticalState::kAscending : VerticalState::kDescending;
  via_ = classify();
  pending_via_ = via_;
  holding_ = slow_ = confirming_ = false;
  // A pause on a landing does not start the floor count afresh.
  const bool continues = candidate_dir_ == last_move_dir_ &&
                         seconds_between(t_us, last_move_end_us_) <= settings_.floor_continue_s;
  if (!continues) floor_ref_m_ = candidate_h_m_;
  stop_ref_m_ = baro_lp_.y;
  stop_ref_us_ = t_us;
  stop_baro_sum_m_ = 0.0f;
  stop_baro_count_ = 0;
  emit_vertical(sink, candidate_t_us_, t_us, report_h_m_);
}

void VerticalMotion::update_period_terms() {
  terms_period_s_ = baro_period_s_;
  noise_scale_ = period_noise_scale();
  stop_hysteresis_m_ = stop_hysteresis_m();
  // A move is confirmed by a change beyond the noise of the difference it
  // is judged on (the smoothed readings against the level), as its stop.
  stop_noise_m_ = stop_noise_m();
  confirm_change_m_ = std::fmax(settings_.confirm_change_m, stop_noise_m_);
  stop_span_s_ = stop_span_s();
  confirm_hold_s_ = baro_span_s(settings_.confirm_hold_s);
  level_hold_s_ = baro_span_s(settings_.level_hold_s);
  // A hold of the speed ends a move only once a move at the moving speed
  // would have taken the readings past their noise: a slow barometer's
  // speed is its readings' noise over a few periods (at 1 Hz it dips below
  // the level speed on a landing and ended climbs a flight early).
  speed_hold_s_ = std::fmax(level_hold_s_, stop_noise_m_ / settings_.move_speed_mps);
  // The speed is smoothed over at least a few barometer periods: between
  // slow readings it is the acceleration's guess alone. Re-tuned at the
  // next sample.
  speed_tau_s_ = baro_span_s(settings_.speed_tau_s);
  window_slots_ = static_cast<int32_t>(std::lround(baro_span_s(settings_.floor_window_s) / slot_s_));
  speed_dt_s_ = 0.0f;
}

float VerticalMotion::period_noise_scale() const {
  // The filter's response time goes as (R T / q)^(1/4) for readings of
  // variance R every T s: a slower barometer would leave the filter coasting
  // on an unmodelled acceleration (a lift's stop) for several readings.
  // Growing q with T keeps the response of the reference period.
  return std::fmax(1.0f, baro_period_s_ / settings_.noise_reference_period_s);
}

float VerticalMotion::smoothed_reading_sd_m() const {
  // A one-pole low-pass of gain k passes k / (2 - k) of white noise's variance.
  const float k = baro_period_s_ / (settings_.level_altitude_tau_s + baro_period_s_);
  return std::sqrt(baro_var_m2_ * k / (2.0f - k));
}

float VerticalMotion::stop_hysteresis_m() const {
  // At least three standard deviations of the difference between two
  // smoothed readings (the one the move last went on at, and the latest),
  // or the noise alone would make a stopped ride go on.
  return std::fmax(settings_.stop_hysteresis_floors * settings_.floor_height_m, stop_noise_m());
}

float VerticalMotion::stop_noise_m() const {
  return kStopNoiseSigmas * std::sqrt(2.0f) * smoothed_reading_sd_m();
}

float VerticalMotion::stop_span_s() const {
  // Long enough for the slowest move to go on by the hysteresis.
  return std::fmax(baro_span_s(settings_.level_hold_s), stop_hysteresis_m() / settings_.move_speed_mps);
}

float VerticalMotion::baro_span_s(float duration_s) const {
  return std::fmax(duration_s, settings_.min_baro_periods * baro_period_s_);
}

int VerticalMotion::slot_index(int32_t slot) {
  const int32_t i = slot % kHistorySlots;
  return static_cast<int>(i < 0 ? i + kHistorySlots : i);
}

void VerticalMotion::record_reading(int64_t t_us, float altitude_m) {
  if (!(slot_s_ > 0.0f)) return;
  const float since_s = seconds_between(t_us, start_us_);
  const auto slot = static_cast<int32_t>(since_s / slot_s_);
  if (history_head_ < 0 || slot > history_head_) {
    // Slots skipped (or all of them, after a hole) start empty.
    const int32_t first = history_head_ < 0 || slot - history_head_ > kHistorySlots ? slot - kHistorySlots + 1
                                                                                    : history_head_ + 1;
    for (int32_t k = first; k <= slot; ++k) history_[slot_index(k)] = {};
    history_head_ = slot;
  } else if (slot <= history_head_ - kHistorySlots) {
    return;  // older than the history (time stamps out of order)
  }
  ReadingSlot& r = history_[slot_index(slot)];
  r.sum_m += altitude_m - start_h0_m_;
  r.sum_t_s += since_s - static_cast<float>(slot) * slot_s_;
  if (r.n < UINT16_MAX) ++r.n;
}

bool VerticalMotion::window_mean(int64_t t_us, int64_t* mean_t_us, float* mean_m) const {
  if (history_head_ < 0 || !(slot_s_ > 0.0f)) return false;
  // The slots nearest a window centred on t_us, within the history.
  const auto centre = static_cast<int32_t>(std::lround(seconds_between(t_us, start_us_) / slot_s_));
  const int32_t half = window_slots_ / 2 > 0 ? window_slots_ / 2 : 1;
  int32_t first = centre - half, last = centre + half - 1;
  if (first <= history_head_ - kHistorySlots) first = history_head_ - kHistorySlots + 1;
  if (last > history_head_) last = history_head_;
  float sum_m = 0.0f, sum_t_s = 0.0f;
  uint32_t n = 0;
  for (int32_t k = first; k <= last; ++k) {
    const ReadingSlot& r = history_[slot_index(k)];
    sum_m += r.sum_m;
    sum_t_s += r.sum_t_s + static_cast<float>(r.n) * static_cast<float>(k) * slot_s_;
    n += r.n;
  }
  if (n == 0) return false;
  *mean_m = start_h0_m_ + sum_m / static_cast<float>(n);
  *mean_t_us = start_us_ + static_cast<int64_t>(sum_t_s / static_cast<float>(n) / kSecondsPerMicro);
  return true;
}

bool VerticalMotion::floor_reached(int dir, float altitude_m) const {
  // A change within floor_tolerance_floors of a whole floor is one: the
  // readings' noise must not decide a ride that stops at a floor's height.
  const float reach_m = settings_.floor_height_m * (1.0f - settings_.floor_tolerance_floors);
  return static_cast<float>(dir) * (altitude_m - floor_ref_m_) >= reach_m;
}

void VerticalMotion::count_floors(int dir, float altitude_m, float report_m, int64_t t_us) {
  if (!(settings_.floor_height_m > 0.0f) || !floor_reached(dir, altitude_m)) return;
  // The floors reached at once, by arithmetic: a fast lift read by a slow
  // barometer passes tens at a stop, a pressure step hundreds. They are owed
  // and paid at most max_floor_events_per_sample a sample (the same t,
  // altitude and means) at the end of on_imu, on_baro and on_end, so that
  // no sample emits more.
  const float reach_m = settings_.floor_height_m * (1.0f - settings_.floor_tolerance_floors);
  const float excess_m = static_cast<float>(dir) * (altitude_m - floor_ref_m_) - reach_m;
  const auto n = static_cast<int32_t>(std::fmin(std::floor(excess_m / settings_.floor_height_m) + 1.0f,
                                                static_cast<float>(kMaxOwedFloors)));
  floor_ref_m_ += static_cast<float>(dir * n) * settings_.floor_height_m;
  // (floors owed the other way, a few samples old, net out: both are the
  // readings' word on the same few metres)
  owed_floors_ += dir * n;
  owed_t_us_ = t_us;
  owed_altitude_m_ = report_m;
  owed_via_ = via_;
}

void VerticalMotion::pay_floors(int64_t t_emit_us, EventSink& sink) {
  const int dir = owed_floors_ > 0 ? 1 : -1;
  const int per_sample = settings_.max_floor_events_per_sample > 0 ? settings_.max_floor_events_per_sample : 1;
  // In time order, as VERTICAL events: a floor counted at a stop, on the
  // stop's mean, can be dated before one counted on the way (pipeline_fuzz).
  if (floor_emitted_ && owed_t_us_ < last_floor_t_us_) owed_t_us_ = last_floor_t_us_;
  floor_emitted_ = true;
  last_floor_t_us_ = owed_t_us_;
  for (int i = 0; i < per_sample && owed_floors_ != 0; ++i) {
    owed_floors_ -= dir;
    floors_ += dir;
    Event e;
    e.cls = EventClass::kFloor;
    e.t_us = owed_t_us_;
    e.t_emit_us = t_emit_us;
    e.floor = FloorPayload{static_cast<int8_t>(dir), owed_via_, owed_altitude_m_};
    sink.emit(e);
  }
}

void VerticalMotion::end_move(int64_t t_us, int64_t since_us, float end_h_m, EventSink& sink) {
  const int dir = state_ == VerticalState::kAscending ? 1 : -1;
  // The floor the readings over the stop reached (the smoothed one lags).
  // (at the stop's altitude: the filter's may still be coasting past it)
  count_floors(dir, end_h_m, end_h_m, t_us);
  last_move_dir_ = static_cast<int8_t>(dir);
  last_move_end_us_ = t_us;
  state_ = VerticalState::kLevel;
  via_ = pending_via_ = VerticalVia::kUnknown;
  candidate_dir_ = 0;
  holding_ = false;
  // The next move starts from this level.
  level_h_m_ = end_h_m;
  level_since_us_ = since_us;
  level_lp_started_ = true;
  start_level_snapshots(t_us, true);
  emit_vertical(sink, since_us, t_us, end_h_m);
}

void VerticalMotion::start_level_snapshots(int64_t t_us, bool settled) {
  level_snap_h_m_ = level_old_h_m_ = level_h_m_;
  level_snap_us_ = t_us;
  level_snaps_ = settled ? 2 : 0;
}

void VerticalMotion::update_level(int64_t t_us) {
  // It runs on while a candidate waits to be confirmed (the candidate keeps
  // the level it started from), so that a candidate of the speed's noise
  // does not hold it at a noisy value.
  // While the smoothed readings are still the running mean of all of them
  // (their first level_altitude_tau_s), they are the level: smoothing them
  // again would keep the first few readings' noise for seconds (a first
  // reading 1.5 m high made a false descent from the start).
  level_h_m_ = baro_lp_.averaging ? baro_lp_.y : level_h_m_ + level_k_ * (baro_lp_.y - level_h_m_);
  // The level as it was between one and two holds ago: the speed passes
  // the onset only a while after the move began (its smoothing, and at
  // 1 Hz four readings), and until then the level follows the move.
  if (seconds_between(t_us, level_snap_us_) >= level_hold_s_) {
    level_old_h_m_ = level_snap_h_m_;
    level_snap_h_m_ = level_h_m_;
    level_snap_us_ = t_us;
    if (level_snaps_ < 2) ++level_snaps_;
  }
}

void VerticalMotion::end_move_at_hold(int64_t t_us, EventSink& sink) {
  // Reported when the move ended, at the altitude it ended at: the mean
  // barometric altitude over the hold, when the device was level (the
  // filter's constant-speed model overshoots a lift's stop a little).
  // When the readings stopped going on before the hold began and more of
  // them lie since (a slow barometer, a stream that ends early in the
  // hold), their mean is the better one.
  if (stop_baro_count_ > hold_baro_count_) {
    end_move(t_us, stop_ref_us_, stop_baro_sum_m_ / static_cast<float>(stop_baro_count_), sink);
    return;
  }
  const float end_h_m = hold_baro_count_ > 0 ? hold_baro_sum_m_ / static_cast<float>(hold_baro_count_)
                                              : (slow_ ? slow_h_m_ : hold_h_m_);
  end_move(t_us, slow_ ? slow_since_us_ : hold_start_us_, end_h_m, sink);
}

void VerticalMotion::on_end(int64_t t_us, EventSink& sink) {
  end_stream(t_us, sink);
  if (owed_floors_ != 0) pay_floors(t_us, sink);
}

void VerticalMotion::end_stream(int64_t t_us, EventSink& sink) {
  if (!initialised_) return;
  if (state_ == VerticalState::kLevel) {
    // A move whose change was there but had not yet held confirm_hold_s
    // when the stream ended (a clip cut early in a ride) is reported: there
    // is nothing left to wait for.
    if (confirming_) start_move(t_us, sink);
    return;
  }
  // Already slower than level_speed_mps: the move ended; a clip cut while
  // the ride is still going ends moving.
  if (holding_) {
    end_move_at_hold(t_us, sink);
    return;
  }
  // One whose readings have not gone on for a hold before the end has
  // stopped, only not for long enough to be told: its floors are counted as
  // at a stop, on the mean of those readings. (A ride still going on is
  // left where it got to: the readings lag it.)
  if (stop_baro_count_ > 0 && seconds_between(t_us, stop_ref_us_) >= level_hold_s_) {
    const float reached_m = stop_baro_sum_m_ / static_cast<float>(stop_baro_count_);
    count_floors(state_ == VerticalState::kAscending ? 1 : -1, reached_m, reached_m, t_us);
  }
}

void VerticalMotion::update_state(int64_t t_us, EventSink& sink) {
  const float dt_s = clock_started_ ? seconds_between(t_us, last_t_us_) : 0.0f;
  last_t_us_ = t_us;
  clock_started_ = true;
  // (update_period_terms clears speed_dt_s_ when speed_tau_s_ changes)
  if (dt_s > 0.0f && std::fabs(dt_s - speed_dt_s_) > kRetuneFraction * speed_dt_s_) {
    speed_lp_.configure(speed_tau_s_, dt_s);
    level_k_ = 1.0f - std::exp(-dt_s / settings_.level_altitude_tau_s);
    speed_dt_s_ = dt_s;
  }
  const float v = speed_lp_.update(v_mps_);

  if (state_ == VerticalState::kLevel) {
    if (confirming_) {
      // The change must last: a pressure transient (a door, a gust) moves
      // the altitude by metres and back within a second or two; a climb or
      // a ride stays where it got to.
      motion_sum_ += std::sqrt(motion_sq_mps4_) * dt_s;
      motion_time_s_ += dt_s;
      if (candidate_dir_ * (baro_lp_.y - candidate_h_m_) >= confirm_change_m_) {
        if (seconds_between(t_us, confirm_since_us_) >= confirm_hold_s_) start_move(t_us, sink);
        return;
      }
      confirming_ = false;
      candidate_dir_ = 0;
    }
    if (level_lp_started_) update_level(t_us);
    int8_t dir = v > settings_.onset_speed_mps ? 1 : (v < -settings_.onset_speed_mps ? -1 : 0);
    // No level to move from before a few readings have placed it.
    if (static_cast<float>(baro_lp_n_) < settings_.min_baro_periods) dir = 0;
    if (dir != 0) candidate_seen_us_ = t_us;
    // A candidate back behind where it started from was the speed's noise.
    const bool went_back = candidate_dir_ * (baro_lp_.y - candidate_h_m_) < 0.0f;
    // A slow step or a landing inside a move keeps its onset (as the move's
    // end needs the hold), for the hold plus what a slow barometer's longer
    // speed smoothing adds to a dip (at 1 Hz 3 s: a landing's dip outlasted
    // 4 s, and the level then followed the climb until the next onset).
    const float keep_s = settings_.level_hold_s + speed_tau_s_ - settings_.speed_tau_s;
    if (dir == 0 && candidate_dir_ != 0 && !went_back && seconds_between(t_us, candidate_seen_us_) < keep_s) {
      return;
    }
    if (dir == 0) {
      // The level's own altitude, smoothed: where a climb or descent starts
      // from (the speed passes the onset only once the move is under way).
      // From the readings: the filter's altitude overshoots a stop and
      // would make its way back a move.
      if (!level_lp_started_) {
        level_since_us_ = t_us;
        level_h_m_ = baro_lp_.y;
        start_level_snapshots(t_us, false);
        level_lp_started_ = true;
      }
      candidate_dir_ = 0;
      return;
    }
    if (dir != candidate_dir_) {
      candidate_dir_ = dir;
      candidate_t_us_ = t_us;
      // The move starts from the level before it: the one a hold or two
      // ago, once there is one (the first readings' level is their noise).
      candidate_h_m_ = !level_lp_started_ ? baro_lp_.y : (level_snaps_ >= 2 ? level_old_h_m_ : level_h_m_);
      // Without a level of level_hold_s before it, the move was already
      // under way at the first reading (a clip cut mid-ride).
      const bool had_level = level_lp_started_ && seconds_between(t_us, level_since_us_) >= settings_.level_hold_s;
      candidate_from_start_ = !had_level && last_move_dir_ == 0;
      onset_h_m_ = h_m_;
      // Reported from the readings themselves, which are unbiased where the
      // device was level; the filter's altitude takes up any bias of the
      // acceleration through its speed.
      report_h_m_ = level_lp_started_ ? baro_lp_.y : h_m_;
      motion_sum_ = motion_time_s_ = 0.0f;
    }
    motion_sum_ += std::sqrt(motion_sq_mps4_) * dt_s;
    motion_time_s_ += dt_s;
    if (dir * (baro_lp_.y - candidate_h_m_) >= confirm_change_m_ &&
        dir * v >= settings_.move_speed_mps) {
      confirming_ = true;
      confirm_since_us_ = t_us;
    }
    return;
  }

  const int dir = state_ == VerticalState::kAscending ? 1 : -1;
  const float motion_mps2 = std::sqrt(motion_sq_mps4_);
  motion_sum_ += motion_mps2 * dt_s;
  motion_time_s_ += dt_s;
  // Floors: one event per floor height changed since the onset, on the
  // smoothed readings (the filter overshoots a lift's stop by up to a metre,
  // past a floor's line), where they last went on by the stop's hysteresis:
  // on the way a floor is counted only as the readings go on past it; one a
  // ride stops short of is counted at the stop, on the stop's mean. (Counted
  // on every smoothed reading, their noise alone took them past a line a
  // metre beyond a 1 Hz ride's stop while it waited there: lift_medium's
  // 13.6 m gave a 5th floor in 12 of 54 runs.)
  // Reported where and when the readings themselves put the device as it
  // passed the line: the mean of those around the time the smoothed ones
  // were there (level_altitude_tau_s earlier: a first-order low-pass follows
  // a steady ride that late, whatever its speed). The filter's altitude,
  // reported before, coasts past a lift's stop and lags its start without a
  // gyroscope (up to 1.5 m at 25 Hz).
  if (floor_reached(dir, stop_ref_m_)) {
    const auto lag_us = static_cast<int64_t>(settings_.level_altitude_tau_s / kSecondsPerMicro);
    int64_t floor_t_us = t_us;
    float floor_m = h_m_;
    window_mean(stop_ref_us_ - lag_us, &floor_t_us, &floor_m);
    count_floors(dir, stop_ref_m_, floor_m, floor_t_us);
  }
  // A lift stopped: the readings have not gone on by a fraction of a floor
  // for the hold, while the filter's speed may still be coasting on past the
  // stop (in a smooth ride it trusts the acceleration). Stairs pause on the
  // landings, and there the filter follows the readings: a walking body
  // (as much motion as stairs need) is ended by the speed's hold alone. (At
  // 1 Hz a climb of 0.21 m/s with its landings goes on by 2.25 m in the
  // 10.7 s the stop waits for 1.6 m, with 0.53 m of noise on that
  // difference: the readings' stop ended climbs a flight early.)
  const bool body_still = motion_mps2 < settings_.stairs_min_motion_mps2;
  if (dir * (baro_lp_.y - stop_ref_m_) > stop_hysteresis_m_) {
    stop_ref_m_ = baro_lp_.y;
    stop_ref_us_ = t_us;
    stop_baro_sum_m_ = 0.0f;
    stop_baro_count_ = 0;
  } else if (body_still && seconds_between(t_us, stop_ref_us_) >= stop_span_s_ && stop_baro_count_ > 0) {
    end_move(t_us, stop_ref_us_, stop_baro_sum_m_ / static_cast<float>(stop_baro_count_), sink);
    return;
  }
  // The move ended where the speed fell below the moving speed for good.
  if (dir * v >= settings_.move_speed_mps) {
    slow_ = false;
  } else if (!slow_) {
    slow_ = true;
    slow_since_us_ = t_us;
    slow_h_m_ = h_m_;
  }
  // A hold starts below the level speed and lasts until the move resumes
  // (above the moving speed): the speed's noise while standing after a
  // walk (wrist, doors) does not restart it.
  if (dir * v < settings_.level_speed_mps || (holding_ && dir * v < settings_.move_speed_mps)) {
    if (!holding_) {
      holding_ = true;
      hold_start_us_ = t_us;
      hold_h_m_ = h_m_;
      hold_baro_sum_m_ = 0.0f;
      hold_baro_count_ = 0;
    }
    if (seconds_between(t_us, hold_start_us_) >= speed_hold_s_) end_move_at_hold(t_us, sink);
    return;
  }
  holding_ = false;
  // The means, re-judged as the ride goes on; a change must hold a while.
  const VerticalVia via = classify();
  if (via != pending_via_) {
    pending_via_ = via;
    pending_since_us_ = t_us;
  } else if (via != via_ && seconds_between(t_us, pending_since_us_) >= settings_.via_hold_s) {
    via_ = via;
    emit_vertical(sink, t_us, t_us, h_m_);
  }
}

}  // namespace kinema
