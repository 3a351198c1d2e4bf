#include "features/step_detector.hpp"

#include <cmath>
#include <cstdint>

#include "engine/attitude.hpp"
#include "engine/fast_math.hpp"
#include "engine/positive_finite.hpp"

namespace kinema {
namespace {

constexpr float kUsPerS = 1e6f;
constexpr float kSPerMin = 60.0f;
constexpr float kTwoPi = 6.28318530718f;
/// Tilt spreads at or above this disable the tilt check, deg.
constexpr float kTiltCheckOffDeg = 90.0f;
/// The filters are re-tuned when the mean sampling interval moves by more
/// than this fraction from the one they were tuned for.
constexpr float kRetuneFraction = 0.1f;
/// Time constant of the mean sampling interval, in samples.
constexpr float kDtAverageSamples = 50.0f;
/// Candidates of an early start: two step intervals.
constexpr int kEarlyRun = 3;

/// The decimated ring holds the signal as int16 at this scale (1 mm/s^2 per
/// LSB): far finer than a step's 1-10 m/s^2 and the filter's noise, and the
/// correlation is scale-free. Saturates at +-32 m/s^2, above the largest
/// step height accepted (max_height_mps2).
constexpr float kRingLsbPerMps2 = 1000.0f;
constexpr float kRingFullScaleMps2 = 32.0f;

/// The swing ring holds the rotation rate at 1 mrad/s per LSB, saturating at
/// +-32 rad/s (beyond any limb's swing; the pipeline refuses rates over 70).
constexpr float kSwingLsbPerRps = 1000.0f;
constexpr float kSwingFullScaleRps = 32.0f;

/// Time differences go through 32 bits: every one this detector compares is
/// a few seconds, and on a Cortex-M4F int32 <-> float is one instruction while
/// int64 <-> float are libgcc routines (2 KiB of flash with the soft double
/// they pull in). Beyond +-2147 s a difference saturates there.
constexpr int64_t kMaxDeltaUs = INT32_MAX;
float seconds(int64_t us) {
  const int64_t c = us > kMaxDeltaUs ? kMaxDeltaUs : (us < -kMaxDeltaUs ? -kMaxDeltaUs : us);
  return static_cast<float>(static_cast<int32_t>(c)) / kUsPerS;
}
int64_t micros(float s) {
  constexpr float kMaxDeltaS = 2147.0f;
  const float c = s > kMaxDeltaS ? kMaxDeltaS : (s < -kMaxDeltaS ? -kMaxDeltaS : s);
  return static_cast<int32_t>(c * kUsPerS);
}
float clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }
/// Nearest integer, halves away from zero (as lround, without pulling libm's
/// lroundf into a pedometer-only image: 104 B of flash).
int32_t round_to_int(float x) { return static_cast<int32_t>(x >= 0.0f ? x + 0.5f : x - 0.5f); }
/// min / max of finite values (the pipeline refuses non-finite samples):
/// compares inline, where std::fmin / std::fmax, which handle NaN, are calls
/// into libm (120 B of a pedometer-only image).
float minf(float a, float b) { return b < a ? b : a; }
float maxf(float a, float b) { return b > a ? b : a; }
/// Lowest and highest height of n candidates.
template <typename C>
void height_range(const C* c, int n, float& lo, float& hi) {
  lo = hi = c[0].height;
  for (int i = 1; i < n; ++i) {
    lo = minf(lo, c[i].height);
    hi = maxf(hi, c[i].height);
  }
}

/// Normalised autocorrelation of a ring of D-component samples: the latest
/// `window` against the `window` that ends `lag` samples earlier, per-component
/// means removed, dot products summed. at(back, d): component d of the sample
/// `back` places back (1: the latest). `flat` when either window is constant.
template <int D, typename At>
float ring_correlation(const At& at, int lag, int window, float flat) {
  float mean_a[D] = {}, mean_b[D] = {};
  for (int i = 1; i <= window; ++i) {
    for (int d = 0; d < D; ++d) {
      mean_a[d] += at(i, d);
      mean_b[d] += at(i + lag, d);
    }
  }
  for (int d = 0; d < D; ++d) {
    mean_a[d] /= static_cast<float>(window);
    mean_b[d] /= static_cast<float>(window);
  }
  float ab = 0.0f, aa = 0.0f, bb = 0.0f;
  for (int i = 1; i <= window; ++i) {
    for (int d = 0; d < D; ++d) {
      const float a = at(i, d) - mean_a[d], b = at(i + lag, d) - mean_b[d];
      ab += a * b;
      aa += a * a;
      bb += b * b;
    }
  }
  const float denom = std::sqrt(aa * bb);
  return denom > 0.0f ? ab / denom : flat;
}

/// x (in LSBs) rounded to int16, saturating at +-full_scale_lsb.
int16_t to_lsb(float x, float full_scale_lsb) {
  return static_cast<int16_t>(round_to_int(clampf(x, -full_scale_lsb, full_scale_lsb)));
}

}  // namespace

#if KINEMA_WITH_ATTITUDE
void StepSwingRing::reset() {
  head_ = count_ = n_ = 0;
  sum_ = Vec3{0.0f, 0.0f, 0.0f};
}

void StepSwingRing::add(const Vec3& w) {
  sum_ += w;
  ++n_;
}

void StepSwingRing::close_period(const Vec3& g) {
  if (n_ == 0) {
    // Below kRateHz x 2 a sample can span two periods: the second holds the
    // first's value, so that the lags stay in seconds at any rate.
    if (count_ == 0) return;
    ring_[head_] = ring_[(head_ - 1 + kSize) % kSize];
    head_ = (head_ + 1) % kSize;
    if (count_ < kSize) ++count_;
    return;
  }
  const Vec3 w = sum_ * (1.0f / static_cast<float>(n_));
  const float gg = g.norm_sq();
  const float k = gg > 0.0f ? w.dot(g) / gg : 0.0f;
  // The rate about the horizontal: w less its component along gravity.
  const Vec3 h_lsb = (w - g * k) * kSwingLsbPerRps;
  constexpr float kFullScaleLsb = kSwingFullScaleRps * kSwingLsbPerRps;
  Sample& q = ring_[head_];
  q.x = to_lsb(h_lsb.x, kFullScaleLsb);
  q.y = to_lsb(h_lsb.y, kFullScaleLsb);
  q.z = to_lsb(h_lsb.z, kFullScaleLsb);
  head_ = (head_ + 1) % kSize;
  if (count_ < kSize) ++count_;
  sum_ = Vec3{0.0f, 0.0f, 0.0f};
  n_ = 0;
}

float StepSwingRing::correlation(float lag_s, float window_s) const {
  const int lag = round_to_int(lag_s * static_cast<float>(kRateHz));
  const int window = round_to_int(window_s * static_cast<float>(kRateHz));
  if (lag < 1 || window < 2 || lag + window > count_) return 0.0f;
  const auto at = [this](int back, int d) {
    const Sample& q = ring_[(head_ - back + kSize) % kSize];
    return static_cast<float>(d == 0 ? q.x : (d == 1 ? q.y : q.z));
  };
  return ring_correlation<3>(at, lag, window, 0.0f);
}
#endif

StepDetector::StepDetector(const StepDetectorSettings& settings) : settings_(settings) {
  settings_.user_height_m = StepDetectorSettings{}.user_height_m;
  set_user_height_m(settings.user_height_m);
  reset();
}

void StepDetector::reset() {
  state_ = StepCounterState{};
  configured_dt_s_ = mean_dt_s_ = 0.0f;
  lowpass_.reset();
  baseline_.reset();
  signal_ = 0.0f;
  vertical_energy_ = horizontal_energy_ = rotation_energy_ = 0.0f;
  gravity_dir_mean_ = Vec3{0.0f, 0.0f, 0.0f};
  uses_vertical_ = fused_ = false;
  in_lobe_ = false;
  lobe_max_ = valley_ = lobe_valley_ = peak_height_ = 0.0f;
  lobe_before_max_ = lobe_after_max_ = 0.0f;
  lobe_after_seen_ = false;
  lobe_max_t_us_ = 0;
  run_len_ = 0;
  lever_walk_ = false;
  last_sample_t_us_ = 0;
  resume_until_us_ = 0;
  resume_interval_s_ = 0.0f;
  interval_s_ = 0.0f;
  prev_step_t_us_ = 0;
  last_step_latency_s_ = 0.0f;
  ring_head_ = ring_count_ = 0;
  decim_acc_ = decim_elapsed_s_ = 0.0f;
  decim_n_ = 0;
#if KINEMA_WITH_ATTITUDE
  swing_.reset();
  swing_ticks_ = 0;
#endif
}

void StepDetector::set_user_height_m(float height_m) {
  // A height that is no person's would make the distance go back or stop
  // being a number.
  if (positive_finite(height_m)) settings_.user_height_m = height_m;
}

void StepDetector::configure_filters(float dt_s) {
  // Butterworth2 takes a time constant: f_c = sqrt(2) / (2 pi tau).
  const float tau_s = std::sqrt(2.0f) / (kTwoPi * settings_.lowpass_hz);
  lowpass_.configure(tau_s, dt_s);
  baseline_.configure(settings_.baseline_tau_s, dt_s);
  peak_decay_k_ = std::exp(-dt_s / settings_.peak_height_decay_s);
  energy_k_ = 1.0f - std::exp(-dt_s / settings_.energy_tau_s);
  tilt_k_ = 1.0f - std::exp(-dt_s / settings_.tilt_tau_s);
  min_tilt_resultant_ = fast::cos_half_turn(settings_.max_tilt_spread_deg * kRadPerDeg);
  swing_min_tilt_resultant_ = fast::cos_half_turn(settings_.swing_max_tilt_spread_deg * kRadPerDeg);
  accel_min_tilt_resultant_ = fast::cos_half_turn(settings_.accel_max_tilt_spread_deg * kRadPerDeg);
#if KINEMA_WITH_ATTITUDE
  const float lever_mps = settings_.swing_min_linear_per_rotation_mps;
  lever_min_sq_ = lever_mps > 0.0f ? lever_mps * lever_mps : 0.0f;
#endif
  // Group delay of a 2nd-order Butterworth at low frequency: sqrt(2) / omega_c,
  // which is exactly the tau above; the peak is this late behind the step.
  group_delay_s_ = tau_s;
  configured_dt_s_ = dt_s;
  clip_axes_ = settings_.impact_duration_s > 0.0f && settings_.point_sample_full_scale_mps2 > 0.0f &&
               dt_s > settings_.impact_duration_s;
}

void StepDetector::end_walk(bool may_resume) {
  if (state_.walking && may_resume) {
    resume_until_us_ = state_.last_step_t_us + micros(settings_.resume_window_s);
    resume_interval_s_ = interval_s_;
  } else if (!may_resume) {
    resume_until_us_ = 0;
  }
  state_.walking = false;
  lever_walk_ = false;
  prev_step_t_us_ = 0;
  missed_last_ = false;
  state_.cadence_spm = 0.0f;
  run_len_ = 0;
}

void StepDetector::on_gap(int64_t t_us) {
  // A short hole (a sensor delivering in bursts) hides at most part of a
  // step: the filters ride over it and the walk goes on.
  const int64_t hole_us = t_us - last_sample_t_us_;
  if (last_sample_t_us_ != 0 && hole_us > 0 && seconds(hole_us) <= settings_.max_bridged_gap_s) return;
  end_walk(false);
  in_lobe_ = false;
  lowpass_.reset();
  baseline_.reset();
  ring_count_ = 0;
  decim_acc_ = decim_elapsed_s_ = 0.0f;
  decim_n_ = 0;
#if KINEMA_WITH_ATTITUDE
  swing_.reset();
  swing_ticks_ = 0;
#endif
}

void StepDetector::on_imu(const ImuFrame& frame, EventSink& sink) {
  if (frame.sample == nullptr) return;
  const int64_t now_us = frame.sample->t_us;
  last_sample_t_us_ = now_us;
  float dt_s = frame.dt_s;
  if (!(dt_s > 0.0f)) dt_s = mean_dt_s_ > 0.0f ? mean_dt_s_ : 0.0f;
  if (!(dt_s > 0.0f)) return;
  mean_dt_s_ = mean_dt_s_ > 0.0f ? mean_dt_s_ + (dt_s - mean_dt_s_) / kDtAverageSamples : dt_s;
  if (configured_dt_s_ <= 0.0f || std::fabs(mean_dt_s_ / configured_dt_s_ - 1.0f) > kRetuneFraction) {
    configure_filters(mean_dt_s_);
  }

  // 1. Step signal.
  bool vertical = settings_.signal == StepSignal::kVertical;
  if (settings_.signal == StepSignal::kAuto) vertical = frame.fused;
  float x;
  float a_norm = 0.0f;
  if (vertical) {
    // All three world axes go through the filter: the horizontal ones feed the
    // vertical-dominance check of the walking gate.
    const Vec3 lin = lowpass_.update(frame.linear_accel_world_mps2);
    x = lin.z;
    vertical_energy_ += energy_k_ * (lin.z * lin.z - vertical_energy_);
    horizontal_energy_ += energy_k_ * (lin.x * lin.x + lin.y * lin.y - horizontal_energy_);
    // A sample without a gyroscope (the vertical signal forced on an
    // accelerometer-only one) carries no rate: its gyro_rps is nobody's
    // reading and adds nothing to the rotation or the swing.
    if (frame.sample->has_gyro) {
      const Vec3& w = frame.sample->gyro_rps;
      rotation_energy_ += energy_k_ * (w.x * w.x + w.y * w.y + w.z * w.z - rotation_energy_);
#if KINEMA_WITH_ATTITUDE
      swing_.add(w);
#endif
    }
  } else {
    Vec3 a = frame.sample->accel_mps2;
    if (clip_axes_) {
      const float fs = settings_.point_sample_full_scale_mps2;
      a = Vec3{clampf(a.x, -fs, fs), clampf(a.y, -fs, fs), clampf(a.z, -fs, fs)};
    }
    a_norm = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    const float mag = lowpass_.update(Vec3{a_norm, 0.0f, 0.0f}).x;
    x = mag - baseline_.update(mag);
  }
  {
    // Fused: the filter's gravity. Accelerometer alone: the accelerometer's
    // own direction, gravity to within the linear accelerations, which a
    // carried device's walk averages out over tilt_tau_s.
    const Vec3& g = frame.fused ? frame.gravity_device_mps2 : frame.sample->accel_mps2;
    const float g_norm = frame.fused || vertical ? std::sqrt(g.x * g.x + g.y * g.y + g.z * g.z) : a_norm;
    const Vec3& m = gravity_dir_mean_;
    if (g_norm > 0.0f && m.x == 0.0f && m.y == 0.0f && m.z == 0.0f) {
      gravity_dir_mean_ = Vec3{g.x / g_norm, g.y / g_norm, g.z / g_norm};
    } else if (g_norm > 0.0f) {
      const float k = tilt_k_ / g_norm;
      gravity_dir_mean_.x += k * g.x - tilt_k_ * gravity_dir_mean_.x;
      gravity_dir_mean_.y += k * g.y - tilt_k_ * gravity_dir_mean_.y;
      gravity_dir_mean_.z += k * g.z - tilt_k_ * gravity_dir_mean_.z;
    }
  }
  const float x_prev = signal_;
  signal_ = x;
  uses_vertical_ = vertical;
  fused_ = frame.fused;

  // Decimated copy for the stride autocorrelation.
  decim_acc_ += x;
  ++decim_n_;
  decim_elapsed_s_ += dt_s;
  constexpr float kDecimPeriodS = 1.0f / static_cast<float>(kDecimatedRateHz);
  // Below kDecimatedRateHz a sample spans more than one ring period: it fills
  // each of them (held), so that the ring's lags stay in seconds at any rate.
  // Bounded: a bridged hole spans max_bridged_gap_s, a longer one resets the ring.
  int filled = 0;
  for (; decim_elapsed_s_ >= kDecimPeriodS && filled < kRingSize; ++filled) {
    const float mean = decim_acc_ / static_cast<float>(decim_n_);
    ring_[ring_head_] = to_lsb(mean * kRingLsbPerMps2, kRingFullScaleMps2 * kRingLsbPerMps2);
    ring_head_ = (ring_head_ + 1) % kRingSize;
    if (ring_count_ < kRingSize) ++ring_count_;
    decim_elapsed_s_ -= kDecimPeriodS;
#if KINEMA_WITH_ATTITUDE
    constexpr int kSwingTicks = kDecimatedRateHz / StepSwingRing::kRateHz;
    if (vertical && ++swing_ticks_ >= kSwingTicks) {
      swing_.close_period(frame.gravity_device_mps2);
      swing_ticks_ = 0;
    }
#endif
  }
  if (filled > 0) {
    decim_acc_ = 0.0f;
    decim_n_ = 0;
    if (decim_elapsed_s_ >= kDecimPeriodS) decim_elapsed_s_ = 0.0f;  // a hole longer than the ring
  }

  // A walk that has gone quiet ends (the display's cadence drops to 0). Quiet
  // is timed from when the last step became known (its lobe ended), not from
  // its time: the next candidate is known as late after its step as the last
  // one was, and that latency grows behind a low-rate device's own filter and
  // samples (0.2 s at 100 Hz, 0.25-0.3 s at 12.5 Hz), so it cancels out.
  if (state_.walking &&
      seconds(now_us - state_.last_step_t_us) >
          settings_.break_fraction * interval_s_ + settings_.max_emit_delay_s + last_step_latency_s_) {
    end_walk(true);
  }

  // A device that starts tumbling is no longer carried by a walker.
  // (Fused only: the accelerometer's direction also swings with a limb's
  // linear accelerations, and ending walks on it costs the swinging arm.)
  if (state_.walking && fused_ && !walk_tilt_ok()) end_walk(false);

  // 2. Lobes -> candidates.
  peak_height_ *= peak_decay_k_;
  const float enter = maxf(settings_.min_peak_mps2, settings_.peak_fraction * peak_height_);
  const float leave = settings_.release_fraction * enter;
  if (!in_lobe_) {
    valley_ = minf(valley_, x);
    if (x > enter) {
      in_lobe_ = true;
      lobe_max_ = x;
      lobe_max_t_us_ = now_us;
      lobe_before_max_ = x_prev;
      lobe_after_max_ = x;
      lobe_after_seen_ = false;
      lobe_valley_ = valley_;
    }
    return;
  }
  if (x > lobe_max_) {
    lobe_max_ = x;
    lobe_max_t_us_ = now_us;
    lobe_before_max_ = x_prev;
    lobe_after_max_ = x;
    lobe_after_seen_ = false;
  } else if (!lobe_after_seen_) {
    lobe_after_max_ = x;  // the first sample after the maximum
    lobe_after_seen_ = true;
  }
  if (x >= leave) return;
  in_lobe_ = false;
  valley_ = x;
  // The lobe's top lies between samples: a parabola through the highest
  // sample and its two neighbours places it (within a fraction of a sample
  // for a smooth lobe; a 12.5 Hz device's samples are 0.08 s apart, a sixth
  // of a step, where picking the highest sample alone moves the step by up
  // to half of that).
  const float curvature = lobe_before_max_ - 2.0f * lobe_max_ + lobe_after_max_;
  const float shift = curvature < 0.0f ? clampf(0.5f * (lobe_before_max_ - lobe_after_max_) / curvature, -0.5f, 0.5f)
                                       : 0.0f;
  const float top = lobe_max_ - 0.25f * (lobe_before_max_ - lobe_after_max_) * shift;
  peak_height_ += (top - peak_height_) / settings_.peak_height_tau_steps;
  Candidate c;
  c.t_us = lobe_max_t_us_ + micros(shift * mean_dt_s_ - group_delay_s_);
  c.height = top - lobe_valley_;
  on_candidate(c, now_us, sink);
}

void StepDetector::on_candidate(const Candidate& c, int64_t now_us, EventSink& sink) {
  const StepDetectorSettings& s = settings_;
  const bool height_ok = c.height >= s.min_height_mps2 && c.height <= s.max_height_mps2;
  if (state_.walking) {
    const float interval_s = seconds(c.t_us - state_.last_step_t_us);
    if (interval_s < s.min_step_interval_s) return;
    // Same foot to same foot: judged on strides, since with the device on one
    // side of the body (a front pocket) the two steps of a stride peak at
    // uneven intervals while the strides stay regular.
    const float stride_s = 2.0f * interval_s_;
    const float stride_dev_s = prev_step_t_us_ == 0 ? 0.0f : std::fabs(seconds(c.t_us - prev_step_t_us_) - stride_s);
    // An early candidate is a second peak of the last step unless it closes a
    // regular stride.
    if (interval_s < s.extra_peak_fraction * interval_s_ &&
        (prev_step_t_us_ == 0 || stride_dev_s > s.interval_tolerance * stride_s)) {
      return;
    }
    const bool stride_ok = stride_dev_s <= s.walking_stride_tolerance * stride_s;
    if (height_ok && stride_ok && interval_s <= s.break_fraction * interval_s_ &&
        interval_s <= s.max_step_interval_s) {
      // The cadence follows the stride (half of it), steady under uneven steps.
      const float step_s = prev_step_t_us_ == 0 ? interval_s : 0.5f * seconds(c.t_us - prev_step_t_us_);
      interval_s_ += (step_s - interval_s_) / s.cadence_tau_steps;
      missed_last_ = false;
      count_step(c, now_us, sink, true);
      return;
    }
    // One step whose lobe never crossed the threshold (a weak step riding on
    // a slow swing): the candidate lands one stride after the last step. The
    // missed step is counted at the middle (too old for an event of its own)
    // and the walk goes on; two missed in a row end it.
    if (height_ok && !missed_last_ && interval_s <= 2.0f * s.max_step_interval_s &&
        std::fabs(interval_s - stride_s) <= s.walking_stride_tolerance * stride_s) {
      Candidate missed;
      missed.t_us = state_.last_step_t_us + (c.t_us - state_.last_step_t_us) / 2;
      missed.height = c.height;
      interval_s_ += (0.5f * interval_s - interval_s_) / s.cadence_tau_steps;
      count_step(missed, now_us, sink, false);
      count_step(c, now_us, sink, true);
      missed_last_ = true;
      return;
    }
    end_walk(true);
  }
  // Building a run.
  if (run_len_ > 0) {
    const float interval_s = seconds(c.t_us - run_[run_len_ - 1].t_us);
    if (interval_s < s.min_step_interval_s) {
      if (c.height > run_[run_len_ - 1].height) run_[run_len_ - 1] = c;
      return;
    }
    if (interval_s > s.max_step_interval_s) run_len_ = 0;
  }
  if (!height_ok) {
    run_len_ = 0;
    return;
  }
  if (run_len_ == kMaxRun) {
    for (int i = 1; i < kMaxRun; ++i) run_[i - 1] = run_[i];
    --run_len_;
  }
  run_[run_len_++] = c;
  // Confirmed when the run's last min_regular_steps + 1 candidates are
  // regular, or, shortly after a walk ended (a turn, a door), when the last
  // resume_regular_steps + 1 are and keep that walk's cadence.
  // Else, when the last three are alike and walking-sized (early start).
  int n = s.min_regular_steps + 1;
  bool lever = false;
  if (!run_is_regular(n)) {
    n = s.resume_regular_steps + 1;
    bool resumes = c.t_us <= resume_until_us_ && run_is_regular(n);
    if (resumes) {
      const float stride_s = seconds(run_[run_len_ - 1].t_us - run_[run_len_ - 3].t_us);
      resumes = std::fabs(stride_s - 2.0f * resume_interval_s_) <= s.interval_tolerance * 2.0f * resume_interval_s_;
    }
    if (!resumes) {
      n = early_start_length();
#if KINEMA_WITH_ATTITUDE
      if (n == 0) {
        n = swing_start_length();
        lever = n > 0 && !carried_like_walking();
      }
#endif
      if (n == 0) return;
    }
  }
  resume_until_us_ = 0;
  const Candidate* steps = run_ + run_len_ - n;
  interval_s_ = seconds(steps[n - 1].t_us - steps[0].t_us) / static_cast<float>(n - 1);
  state_.walking = true;
  lever_walk_ = lever;
  ++state_.walks;
  for (int i = 0; i < n; ++i) {
    count_step(steps[i], now_us, sink, seconds(now_us - steps[i].t_us) <= s.max_emit_delay_s);
  }
  run_len_ = 0;
}

bool StepDetector::run_is_regular(int n) const {
  const StepDetectorSettings& s = settings_;
  if (n < 3 || n > kMaxRun || run_len_ < n) return false;
  const Candidate* c = run_ + run_len_ - n;
  for (int i = 1; i < n; ++i) {
    const float interval_s = seconds(c[i].t_us - c[i - 1].t_us);
    if (interval_s < s.min_step_interval_s || interval_s > s.max_step_interval_s) return false;
  }
  float hmin, hmax;
  height_range(c, n, hmin, hmax);
  if (hmax > s.max_height_ratio * hmin) return false;
  if (!carried_like_walking()) return false;
  // Regularity is judged per stride (same foot to same foot): with the device
  // on one side of the body (a front pocket) the two steps of a stride can
  // look, and be spaced, unevenly while the strides stay regular.
  const int m = n - 2;
  float strides[kMaxRun];
  float sorted[kMaxRun];
  for (int i = 0; i < m; ++i) {
    strides[i] = seconds(c[i + 2].t_us - c[i].t_us);
    int j = i;  // insertion sort for the median
    for (; j > 0 && sorted[j - 1] > strides[i]; --j) sorted[j] = sorted[j - 1];
    sorted[j] = strides[i];
  }
  const float median_s = (m % 2) ? sorted[m / 2] : 0.5f * (sorted[m / 2 - 1] + sorted[m / 2]);
  for (int i = 0; i < m; ++i) {
    if (std::fabs(strides[i] - median_s) > s.interval_tolerance * median_s) return false;
  }
  for (int i = 1; i < n; ++i) {
    if (seconds(c[i].t_us - c[i - 1].t_us) < s.min_step_share_of_stride * median_s) return false;
  }
  if (s.min_stride_correlation > -1.0f && lag_correlation(median_s, median_s) < s.min_stride_correlation) {
    return false;
  }
  // The candidates are the steps only if the signal does not repeat at half
  // their interval too (then lobes between them merged or missed the threshold).
  if (lag_correlation(0.25f * median_s, 0.5f * median_s) > s.max_half_step_correlation) return false;
  return true;
}

bool StepDetector::carried_like_walking() const {
  // Walking moves the body up and down at every step; a hand waving a device
  // about moves it as much or more sideways.
  if (uses_vertical_ && !vertical_ok()) return false;
  return tilt_ok();
}

int StepDetector::early_start_length() const {
  const StepDetectorSettings& s = settings_;
  if (run_len_ < kEarlyRun || s.early_min_step_correlation > 1.0f) return 0;
  const Candidate* e = run_ + run_len_ - kEarlyRun;
  float hmin, hmax;
  height_range(e, kEarlyRun, hmin, hmax);
  if (hmax > s.early_max_height_mps2 || hmax > s.early_max_height_ratio * hmin) return 0;
  // Each interval back from the newest within early_max_interval_ratio of
  // the mean step: the three's two, then earlier candidates of the run, with
  // heights the full gate would take, that were the walk's first steps
  // (counted, too old for events; the full gate would have counted them later).
  const float step_s = 0.5f * seconds(e[2].t_us - e[0].t_us);
  int n = 1;
  for (; n < run_len_; ++n) {
    const Candidate* f = run_ + run_len_ - n - 1;
    const float i_s = seconds(f[1].t_us - f[0].t_us);
    if (i_s < s.min_step_interval_s || i_s > s.max_step_interval_s || i_s * s.early_max_interval_ratio < step_s ||
        i_s > s.early_max_interval_ratio * step_s ||
        (n >= kEarlyRun && (f[0].height * s.max_height_ratio < hmax || f[0].height > s.max_height_ratio * hmin))) {
      break;
    }
  }
  if (n < kEarlyRun || !carried_like_walking() || lag_correlation(step_s, step_s) < s.early_min_step_correlation ||
      lag_correlation(0.5f * step_s, step_s) > s.max_half_step_correlation) {
    return 0;
  }
  return n;
}

int StepDetector::swing_start_length() const {
#if KINEMA_WITH_ATTITUDE
  const StepDetectorSettings& s = settings_;
  if (!uses_vertical_ || run_len_ < kEarlyRun || s.swing_min_stride_correlation > 1.0f) return 0;
  const Candidate* e = run_ + run_len_ - kEarlyRun;
  const float i1_s = seconds(e[1].t_us - e[0].t_us), i2_s = seconds(e[2].t_us - e[1].t_us);
  const float stride_s = i1_s + i2_s;
  if (minf(i1_s, i2_s) < maxf(s.min_step_interval_s, s.min_step_share_of_stride * stride_s) ||
      maxf(i1_s, i2_s) > s.max_step_interval_s) {
    return 0;
  }
  float hmin, hmax;
  height_range(e, kEarlyRun, hmin, hmax);
  if (hmax > s.max_height_ratio * hmin || !(carried_like_walking() || on_a_long_lever()) ||
      lag_correlation(0.25f * stride_s, 0.5f * stride_s) > s.max_half_step_correlation ||
      swing_.correlation(stride_s, stride_s) < s.swing_min_stride_correlation ||
      swing_.correlation(0.5f * stride_s, stride_s) > s.swing_max_step_correlation) {
    return 0;
  }
  // The run's earlier candidates that keep the stride (each closes one with
  // the candidate two later) and the heights were the walk's first steps.
  int n = kEarlyRun;
  for (; n < run_len_; ++n) {
    const Candidate* f = run_ + run_len_ - n - 1;
    const float i_s = seconds(f[1].t_us - f[0].t_us);
    if (i_s < s.min_step_interval_s || i_s > s.max_step_interval_s ||
        std::fabs(seconds(f[2].t_us - f[0].t_us) - stride_s) > s.interval_tolerance * stride_s ||
        f[0].height * s.max_height_ratio < hmax || f[0].height > s.max_height_ratio * hmin) {
      break;
    }
  }
  return n;
#else
  return 0;
#endif
}

bool StepDetector::vertical_ok() const {
  const StepDetectorSettings& s = settings_;
  if (vertical_energy_ >= s.min_vertical_to_horizontal * horizontal_energy_) return true;
  // A limb's swing (pocket, wrist) may put more in horizontally. The body's
  // bounce then still stands out against the device's rotation, and the
  // horizontal excess is no more than a swing of that rotation rate makes.
  const float k = s.min_vertical_per_rotation_mps, c = s.max_horizontal_per_rotation_mps;
  return fused_ && k > 0.0f && vertical_energy_ >= k * k * rotation_energy_ &&
         horizontal_energy_ <= vertical_energy_ + c * c * rotation_energy_;
}

bool StepDetector::on_a_long_lever() const {
#if KINEMA_WITH_ATTITUDE
  // The limb's tangential acceleration per rad/s of its swing is its radius
  // times the swing's angular frequency; a device pivoting in the hand has a
  // radius of a few cm, one translated by the hand more than an arm's
  // (StepDetectorSettings).
  const float lin_sq = vertical_energy_ + horizontal_energy_;
  const float cap_mps = settings_.swing_max_linear_per_rotation_mps;
  return lever_min_sq_ > 0.0f && lin_sq >= lever_min_sq_ * rotation_energy_ &&
         (cap_mps <= 0.0f || lin_sq <= cap_mps * cap_mps * rotation_energy_) &&
         tilt_resultant_at_least(swing_min_tilt_resultant_);
#else
  return false;
#endif
}

bool StepDetector::tilt_resultant_at_least(float r) const { return gravity_dir_mean_.norm_sq() >= r * r; }

bool StepDetector::walk_tilt_ok() const {
#if KINEMA_WITH_ATTITUDE
  // A walk the long lever opened holds to the swing's own bound.
  if (lever_walk_) return tilt_resultant_at_least(swing_min_tilt_resultant_);
#endif
  return tilt_ok();
}

bool StepDetector::tilt_ok() const {
  const float spread_deg = fused_ ? settings_.max_tilt_spread_deg : settings_.accel_max_tilt_spread_deg;
  if (spread_deg >= kTiltCheckOffDeg) return true;
  return tilt_resultant_at_least(fused_ ? min_tilt_resultant_ : accel_min_tilt_resultant_);
}

float StepDetector::lag_correlation(float lag_s, float window_s) const {
  const int lag = round_to_int(lag_s * static_cast<float>(kDecimatedRateHz));
  const int window = round_to_int(window_s * static_cast<float>(kDecimatedRateHz));
  if (lag < 1 || window < 1 || lag + window > ring_count_) return -1.0f;
  const auto at = [this](int back, int) {
    return static_cast<float>(ring_[(ring_head_ - back + kRingSize) % kRingSize]);
  };
  return ring_correlation<1>(at, lag, window, -1.0f);
}

void StepDetector::count_step(const Candidate& c, int64_t now_us, EventSink& sink, bool emit) {
  const StepDetectorSettings& s = settings_;
  ++state_.total;
  prev_step_t_us_ = state_.walking && state_.total > 1 ? state_.last_step_t_us : 0;
  state_.last_step_t_us = c.t_us;
  last_step_latency_s_ = seconds(now_us - c.t_us);
  state_.cadence_spm = interval_s_ > 0.0f ? kSPerMin / interval_s_ : 0.0f;
  const float ratio = clampf(
      s.step_length_per_height * (1.0f + s.step_length_per_spm * (state_.cadence_spm - s.reference_cadence_spm)),
      s.min_step_length_per_height, s.max_step_length_per_height);
  state_.distance_m += ratio * s.user_height_m;
  if (!emit || seconds(now_us - c.t_us) > s.max_emit_delay_s) {
    ++state_.unemitted;
    return;
  }
  Event e;
  e.cls = EventClass::kStep;
  e.t_us = c.t_us;
  e.t_emit_us = now_us;
  e.step.count = state_.total;
  e.step.cadence_spm = state_.cadence_spm;
  sink.emit(e);
}

}  // namespace kinema
