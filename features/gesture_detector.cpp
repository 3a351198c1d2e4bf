#include "features/gesture_detector.hpp"

#include <cmath>

namespace kinema {
namespace {

constexpr float kTwoPi = 6.28318530717959f;
constexpr float kPi = 3.14159265358979f;
constexpr float kRadPerDeg = kPi / 180.0f;
constexpr float kMicrosPerSecond = 1e6f;
constexpr float kMillisPerSecond = 1e3f;
constexpr float kMaxDurationMs = 65535.0f;  // GesturePayload::duration_ms is 16 bits
/// A change of the sample interval by more than this fraction re-tunes the high-pass.
constexpr float kRetuneFraction = 0.1f;

Direction direction_of(int axis_index, int sign) {
  static constexpr Direction kPos[3] = {Direction::kPosX, Direction::kPosY, Direction::kPosZ};
  static constexpr Direction kNeg[3] = {Direction::kNegX, Direction::kNegY, Direction::kNegZ};
  return sign > 0 ? kPos[axis_index] : kNeg[axis_index];
}

/// The largest and middle eigenvalues of the symmetric 3x3 matrix
/// [a d e; d b f; e f c] (the trigonometric solution of the characteristic
/// cubic, O. K. Smith, CACM 4(4), 1961).
void top_eigenvalues(float a, float b, float c, float d, float e, float f, float& l1, float& l2) {
  const float off = d * d + e * e + f * f;
  const float q = (a + b + c) / 3.0f;
  const float p2 = (a - q) * (a - q) + (b - q) * (b - q) + (c - q) * (c - q) + 2.0f * off;
  const float p = std::sqrt(p2 / 6.0f);
  if (!(p > 0.0f)) {
    l1 = l2 = q;
    return;
  }
  // B = (A - qI) / p; r = det(B) / 2.
  const float ba = (a - q) / p, bb = (b - q) / p, bc = (c - q) / p, bd = d / p, be = e / p, bf = f / p;
  const float det = ba * (bb * bc - bf * bf) - bd * (bd * bc - bf * be) + be * (bd * bf - bb * be);
  const float r = std::fmax(-1.0f, std::fmin(1.0f, det / 2.0f));
  const float phi = std::acos(r) / 3.0f;
  l1 = q + 2.0f * p * std::cos(phi);
  const float l3 = q + 2.0f * p * std::cos(phi + kTwoPi / 3.0f);
  l2 = 3.0f * q - l1 - l3;
}

float median_of_three(float a, float b, float c) {
  return std::fmax(std::fmin(a, b), std::fmin(std::fmax(a, b), c));
}

}  // namespace

const GestureDetector::Lobe& GestureDetector::AxisTrack::kept_lobe(int i) const {
  const int first = count < kMaxLobes ? 0 : count % kMaxLobes;
  return lobes[(first + i) % kMaxLobes];
}

GestureDetector::GestureDetector(const GestureDetectorSettings& settings) : settings_(settings) {
  scale_ = settings_.sensitivity > 0.0f ? 1.0f / settings_.sensitivity : 1.0f;
  reset();
}

void GestureDetector::reset() {
  for (Lowpass1& lp : lp_) lp.reset();
  background_.reset();
  background_still_sq_ = background_before_sq_ = 0.0f;
  lp_dt_s_ = 0.0f;
  stream_s_ = 0.0f;
  held_ = 0;
  for (AxisTrack& a : axes_) a = AxisTrack{};
  active_ = spent_ = false;
  episode_s_ = loud_s_ = quiet_s_ = idle_s_ = 0.0f;
  idle_since_start_ = true;
  quiet_before_ = true;
  previous_peak_mps2_ = episode_peak_mps2_ = 0.0f;
  sum_sq_ = sum_time_s_ = rotation_rad_ = 0.0f;
  rest_gravity_mps2_ = Vec3{};
  for (float& m : moment_) m = 0.0f;
  for (float& p : peak_mps2_) p = 0.0f;
}

void GestureDetector::on_gap(int64_t /*t_us*/) {
  // The motion inside the hole is unknown: drop the episode, start afresh.
  const uint32_t shakes = shakes_, flicks = flicks_;
  reset();
  shakes_ = shakes;
  flicks_ = flicks;
}

void GestureDetector::on_end(int64_t t_us, EventSink& sink) {
  // The recording stopped: the open episode is complete (people, and
  // recordings, stop right after the gesture). Whatever follows is a new stream.
  if (active_) {
    for (AxisTrack& a : axes_) a.current.cut = a.current.sign != 0;
    finish_episode(sink, t_us);
  }
  on_gap(t_us);
}

void GestureDetector::close_lobe(AxisTrack& axis) {
  if (axis.current.sign == 0) return;
  if (active_) {
    axis.lobes[axis.count % kMaxLobes] = axis.current;
    ++axis.count;
  }
  axis.current = Lobe{};
}

void GestureDetector::track_lobe(AxisTrack& axis, float a_mps2, float dt_s) {
  const float deadband = settings_.lobe_deadband_mps2 * scale_;
  const float magnitude = std::fabs(a_mps2);
  if (magnitude <= deadband) {
    axis.since_outside_s += dt_s;
    if (axis.current.sign != 0) axis.current.length_s += dt_s;
    return;
  }
  const int8_t sign = a_mps2 > 0.0f ? 1 : -1;
  if (sign != axis.current.sign) {
    close_lobe(axis);
    axis.current.sign = sign;
    axis.current.cut = stream_s_ < highpass_tau_s();
  }
  axis.since_outside_s = 0.0f;
  axis.current.area_mps += magnitude * dt_s;
  axis.current.length_s += dt_s;
  if (magnitude > axis.current.peak_mps2) axis.current.peak_mps2 = magnitude;
}

void GestureDetector::start_episode(int64_t t_us) {
  active_ = true;
  spent_ = false;
  quiet_before_ = idle_since_start_ || idle_s_ >= settings_.flick_quiet_before_s;
  background_before_sq_ = background_still_sq_;
  previous_peak_mps2_ = quiet_before_ ? 0.0f : std::fmax(previous_peak_mps2_, episode_peak_mps2_);
  episode_peak_mps2_ = 0.0f;
  idle_since_start_ = false;
  episode_s_ = loud_s_ = quiet_s_ = 0.0f;
  sum_sq_ = sum_time_s_ = rotation_rad_ = 0.0f;
  for (float& m : moment_) m = 0.0f;
  for (float& p : peak_mps2_) p = 0.0f;
  float lead_s = 0.0f;  // the lobes under way began before the trigger
  for (AxisTrack& a : axes_) {
    a.count = 0;
    if (a.current.sign != 0 && a.since_outside_s > settings_.episode_end_quiet_s) a.current = Lobe{};
    if (a.current.length_s > lead_s) lead_s = a.current.length_s;
  }
  episode_start_us_ = t_us - static_cast<int64_t>(lead_s * kMicrosPerSecond);
}

bool GestureDetector::lifted_off_level(int axis_index, int move_sign) const {
  if (axis_index != 2 || !(settings_.flick_lift_level_deg > 0.0f)) return false;
  const Vec3& g = rest_gravity_mps2_;
  const float g_norm = g.norm();
  if (!(g_norm > 0.0f) || (g.z > 0.0f) != (move_sign > 0)) return false;  // not upward
  return std::fabs(g.z) >= g_norm * std::cos(settings_.flick_lift_level_deg * kRadPerDeg);
}

bool GestureDetector::reverses_twice(const AxisTrack& axis, int push, int brake, float largest_mps) const {
  const float fraction = settings_.flick_outer_lobe_fraction;
  if (!(fraction > 0.0f)) return false;
  const float outer = fraction * largest_mps;
  bool before = false, after = false;
  for (int i = 0; i < push; ++i) before = before || axis.lobes[i].area_mps >= outer;
  for (int i = brake + 1; i < axis.count; ++i) after = after || axis.lobes[i].area_mps >= outer;
  return before && after;
}

float GestureDetector::highpass_tau_s() const { return 1.0f / (kTwoPi * settings_.highpass_cutoff_hz); }

int GestureDetector::dominant_axis() const {
  int dominant = 0;
  for (int i = 1; i < 3; ++i) {
    if (moment_[i] > moment_[dominant]) dominant = i;
  }
  return dominant;
}

float GestureDetector::planarity() const {
  float l1 = 0.0f, l2 = 0.0f;
  top_eigenvalues(moment_[0], moment_[1], moment_[2], moment_[3], moment_[4], moment_[5], l1, l2);
  return l1 > 0.0f ? l2 / l1 : 1.0f;
}

bool GestureDetector::is_shake() const {
  if (planarity() > settings_.shake_max_planarity) return false;
  const float min_peak = settings_.shake_lobe_peak_mps2 * scale_;
  const AxisTrack& axis = axes_[dominant_axis()];
  const int n = axis.kept();
  float largest = 0.0f;
  for (int i = 0; i < n; ++i) largest = std::fmax(largest, axis.kept_lobe(i).area_mps);
  const float regular = settings_.shake_lobe_fraction * largest;
  int run = 0;
  for (int i = 0; i < n; ++i) {
    const Lobe& lobe = axis.kept_lobe(i);
    // A lobe cut by the start or end of the recording lost area, not strength.
    const bool full = lobe.area_mps >= regular || lobe.cut;
    if (lobe.peak_mps2 >= min_peak && lobe.length_s <= settings_.shake_max_lobe_s && full) {
      if (++run >= settings_.shake_min_lobes) return true;
    } else if (lobe.area_mps >= regular || lobe.peak_mps2 >= min_peak) {
      run = 0;  // a slow or weak swing breaks the rhythm; small jitter does not
    }
  }
  return false;
}

bool GestureDetector::flick_direction(Direction& out) const {
  const float still = settings_.flick_max_background_mps2 * scale_;
  if (background_before_sq_ > still * still) return false;
  const bool stands_out = previous_peak_mps2_ < settings_.flick_standout_ratio * episode_peak_mps2_;
  if (!(quiet_before_ || stands_out) || loud_s_ > settings_.flick_max_duration_s) return false;
  if (rotation_rad_ > settings_.flick_max_rotation_deg * kRadPerDeg) return false;
  const int dominant = dominant_axis();
  const float total_energy = moment_[0] + moment_[1] + moment_[2];
  if (!(total_energy > 0.0f) || moment_[dominant] < settings_.flick_min_linearity * total_energy ||
      peak_mps2_[dominant] < settings_.flick_min_peak_mps2 * scale_) {
    return false;
  }
  const AxisTrack& axis = axes_[dominant];
  const int n = axis.count;
  if (n == 0 || n > kMaxLobes) return false;
  int largest = 0;
  for (int i = 1; i < n; ++i) {
    if (axis.lobes[i].area_mps > axis.lobes[largest].area_mps) largest = i;
  }
  const Lobe& main = axis.lobes[largest];
  if (main.area_mps < settings_.flick_min_velocity_over_background_s * std::sqrt(background_before_sq_)) {
    return false;  // no more than the background's own jitter would give
  }
  if (!(main.length_s > 0.0f) ||
      main.area_mps / (main.length_s * main.length_s) < settings_.flick_min_quickness_mps3 * scale_) {
    return false;
  }
  const float significant = settings_.significant_lobe_fraction * main.area_mps;
  int significant_count = 0;
  for (int i = 0; i < n; ++i) significant_count += axis.lobes[i].area_mps >= significant;
  if (significant_count > settings_.flick_max_lobes) return false;
  for (int k = 0; k < 3; ++k) {
    if (k == dominant) continue;
    int cross = 0;
    for (int i = 0; i < axes_[k].kept(); ++i) cross += axes_[k].kept_lobe(i).area_mps >= significant;
    if (cross > settings_.flick_max_cross_lobes) return false;
  }
  const int sign = main.sign;
  int move_sign;
  int push = largest, brake = largest;  // lobe indices; a lone lobe is both
  if (largest > 0 && axis.lobes[largest - 1].area_mps >= significant) {
    move_sign = -sign;  // braking (or the turn of out-and-back) after the push
    push = largest - 1;
  } else if (largest + 1 < n && axis.lobes[largest + 1].area_mps >= significant) {
    move_sign = sign;   // the push itself, braking after it
    brake = largest + 1;
  } else {
    move_sign = -sign;  // a lone lobe: the sharp stop of a smooth start
  }
  if (reverses_twice(axis, push, brake, main.area_mps)) return false;
  if (lifted_off_level(dominant, move_sign)) return false;
  out = direction_of(dominant, move_sign);
  return true;
}

void GestureDetector::emit_gesture(EventSink& sink, int64_t t_emit_us, GestureKind kind, Direction direction) {
  Event e;
  e.cls = EventClass::kGesture;
  e.t_us = episode_start_us_;
  e.t_emit_us = t_emit_us;
  uint16_t duration_ms = 0;
  float rms = 0.0f;
  if (kind == GestureKind::kShake) {
    const float duration_s = static_cast<float>(last_loud_us_ - episode_start_us_) / kMicrosPerSecond;
    duration_ms = static_cast<uint16_t>(std::fmin(std::fmax(duration_s, 0.0f) * kMillisPerSecond, kMaxDurationMs));
    rms = sum_time_s_ > 0.0f ? std::sqrt(sum_sq_ / sum_time_s_) : 0.0f;
    ++shakes_;
  } else {
    ++flicks_;
  }
  e.gesture = GesturePayload{kind, direction, duration_ms, rms};
  sink.emit(e);
}

void GestureDetector::finish_episode(EventSink& sink, int64_t t_emit_us) {
  for (AxisTrack& a : axes_) close_lobe(a);
  active_ = false;
  idle_s_ = quiet_s_;  // the episode's tail was already quiet
  if (spent_) return;
  Direction direction = Direction::kPosX;
  if (is_shake()) {
    emit_gesture(sink, t_emit_us, GestureKind::kShake, Direction::kPosX);
  } else if (flick_direction(direction)) {
    emit_gesture(sink, t_emit_us, GestureKind::kFlick, direction);
  }
}

bool GestureDetector::start_from_median(const Vec3& a) {
  if (held_ < kStartSamples - 1) {
    held_accel_mps2_[held_++] = a;
    return false;
  }
  // The high-pass starts from the median of the stream's first samples, so
  // that one bad sample cannot set its level (a first reading several m/s^2
  // off the next ones would otherwise ring through the first time constant
  // as a burst of its own); the held samples only set that level. The
  // background starts still, as the high-pass's output does.
  for (int i = 0; i < 3; ++i) {
    lp_[i].y = median_of_three(held_accel_mps2_[0][i], held_accel_mps2_[1][i], a[i]);
    lp_[i].started = true;
  }
  background_.y = 0.0f;
  background_.started = true;
  held_ = kStartSamples;
  return true;
}

void GestureDetector::on_imu(const ImuFrame& frame, EventSink& sink) {
  const float dt_s = frame.dt_s;
  if (!(dt_s > 0.0f) || frame.sample == nullptr) return;
  if (std::fabs(dt_s - lp_dt_s_) > kRetuneFraction * lp_dt_s_) {
    for (Lowpass1& lp : lp_) lp.configure(highpass_tau_s(), dt_s);
    background_.configure(settings_.flick_background_tau_s, dt_s);
    lp_dt_s_ = dt_s;
  }
  // With a gyroscope the attitude knows gravity through rotations; without
  // one the high-pass alone removes it.
  Vec3 a = frame.sample->accel_mps2;
  if (frame.fused) a -= frame.gravity_device_mps2;
  if (held_ != kStartSamples && !start_from_median(a)) return;
  const float lin[3] = {a.x - lp_[0].update(a.x), a.y - lp_[1].update(a.y), a.z - lp_[2].update(a.z)};
  if (stream_s_ < highpass_tau_s()) stream_s_ += dt_s;  // only its settling matters
  const float magnitude_sq = lin[0] * lin[0] + lin[1] * lin[1] + lin[2] * lin[2];
  const float trigger = settings_.trigger_mps2 * scale_;
  const bool loud = magnitude_sq > trigger * trigger;
  const float deadband_sq = settings_.lobe_deadband_mps2 * scale_ * settings_.lobe_deadband_mps2 * scale_;

  if (!active_ && magnitude_sq <= deadband_sq) {
    // Between episodes and still: the slow part of the acceleration is
    // gravity's reaction (plus the fused gravity already taken out). Kept
    // from the last still sample, before the onset of the next burst.
    rest_gravity_mps2_ = Vec3{lp_[0].y, lp_[1].y, lp_[2].y};
    if (frame.fused) rest_gravity_mps2_ += frame.gravity_device_mps2;
  }
  if (!active_ && loud) start_episode(frame.sample->t_us);
  if (!active_) {
    const float background_sq = background_.update(magnitude_sq);
    // The move begins where the hand leaves the dead band, which may be a few
    // tenths of a second before the trigger (a smooth start): the background
    // is what came before that, not the move's own onset.
    if (magnitude_sq <= deadband_sq) background_still_sq_ = background_sq;
  }
  for (int i = 0; i < 3; ++i) track_lobe(axes_[i], lin[i], dt_s);
  if (!active_) {
    idle_s_ += dt_s;
    return;
  }
  episode_s_ += dt_s;
  if (spent_) {
    // Locomotion or handling: wait for the quiet that ends it.
    quiet_s_ = loud ? 0.0f : quiet_s_ + dt_s;
    if (quiet_s_ >= settings_.episode_end_quiet_s) finish_episode(sink, frame.sample->t_us);
    return;
  }
  sum_sq_ += magnitude_sq * dt_s;
  sum_time_s_ += dt_s;
  moment_[0] += lin[0] * lin[0] * dt_s;
  moment_[1] += lin[1] * lin[1] * dt_s;
  moment_[2] += lin[2] * lin[2] * dt_s;
  moment_[3] += lin[0] * lin[1] * dt_s;
  moment_[4] += lin[0] * lin[2] * dt_s;
  moment_[5] += lin[1] * lin[2] * dt_s;
  if (frame.sample->has_gyro) rotation_rad_ += frame.sample->gyro_rps.norm() * dt_s;
  if (loud) {
    quiet_s_ = 0.0f;
    loud_s_ += dt_s;
    last_loud_us_ = frame.sample->t_us;
    for (int i = 0; i < 3; ++i) peak_mps2_[i] = std::fmax(peak_mps2_[i], std::fabs(lin[i]));
    episode_peak_mps2_ = std::fmax(episode_peak_mps2_, std::sqrt(magnitude_sq));
  } else {
    quiet_s_ += dt_s;
  }
  if (episode_s_ > settings_.max_episode_s) {
    spent_ = true;
  } else if (quiet_s_ >= settings_.episode_end_quiet_s) {
    finish_episode(sink, frame.sample->t_us);
  }
}

}  // namespace kinema
