#include "engine/attitude_filter.hpp"

#include <cmath>

#include "engine/attitude.hpp"
#include "engine/config.hpp"
#include "engine/fast_math.hpp"

namespace kinema {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kDegToRad = kPi / 180.0f;
/// Below this half-angle the exponential map uses its Taylor series (error < 1e-9).
constexpr float kSeriesHalfAngle_rad = 0.02f;
/// Accelerometer and field vectors shorter than this carry no direction.
constexpr float kMinVectorNorm = 1e-6f;

/// q * exp(w dt / 2): integrates a constant body rate over dt. The series
/// branch keeps |dq| = 1 to float precision, so a product of unit
/// quaternions only needs the cheap first-order renormalisation.
Quat integrate_rate(const Quat& q, const Vec3& w_rps, float dt_s) {
  const float half_angle_sq = 0.25f * w_rps.norm_sq() * dt_s * dt_s;
  float c, s_over_angle;  // cos(h), sin(h)/|w| with h = |w| dt / 2
  if (half_angle_sq < kSeriesHalfAngle_rad * kSeriesHalfAngle_rad) {
    c = 1.0f - 0.5f * half_angle_sq + half_angle_sq * half_angle_sq / 24.0f;
    s_over_angle = 0.5f * dt_s * (1.0f - half_angle_sq / 6.0f);
  } else {
    const float h = std::sqrt(half_angle_sq);
    c = std::cos(h);
    s_over_angle = std::sin(h) / h * 0.5f * dt_s;
  }
  const Quat dq{c, w_rps.x * s_over_angle, w_rps.y * s_over_angle, w_rps.z * s_over_angle};
  return fast::renormalize(q * dq);
}

/// q carried by the small rotation {1, h} (h: half the rotation vector,
/// rad), scaled back to unit length. First order would do for the lead of one
/// period at a sane rate (10 rad/s and 2 ms: 1e-4 deg), but |{1, h}| =
/// sqrt(1 + |h|^2) grows with the rate and the period (70 rad/s at 1 Hz:
/// 17.5), and an attitude off unit length scales every vector it rotates.
/// Normalised, the carry turns by 2 atan |h|: 2 |h| to third order, and less
/// than a half turn however fast the device spins. Below |h|^2 =
/// kLeadSeriesLimit (the usual case) 1 / sqrt(1 + x) is its series
/// 1 - x / 2 + 3 x^2 / 8 (error below 5 x^3 / 16 = 3e-7): no square root or
/// division per sample.
constexpr float kLeadSeriesLimit = 0.01f;
Quat carried(const Quat& q, const Vec3& h) {
  const Quat p = q * Quat{1.0f, h.x, h.y, h.z};
  const float x = h.norm_sq();
  const float k = x < kLeadSeriesLimit ? 1.0f - x * (0.5f - 0.375f * x) : 1.0f / std::sqrt(1.0f + x);
  return {p.w * k, p.x * k, p.y * k, p.z * k};
}

/// Rows of the rotation matrix of a unit quaternion (seed, "Quaternion <=>
/// Rotation Matrix"): R v = q v q^-1.
struct Rows {
  Vec3 r0, r1, r2;
};
Rows rotation_rows(const Quat& q) {
  const float xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const float xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const float wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  return {{1.0f - 2.0f * (yy + zz), 2.0f * (xy - wz), 2.0f * (xz + wy)},
          {2.0f * (xy + wz), 1.0f - 2.0f * (xx + zz), 2.0f * (yz - wx)},
          {2.0f * (xz - wy), 2.0f * (yz + wx), 1.0f - 2.0f * (xx + yy)}};
}

/// The rotation that turns the unit vector a onto +z by the shortest arc.
Quat rotation_to_up(const Vec3& a) {
  const float one_plus_z = 1.0f + a.z;
  if (one_plus_z < kMinVectorNorm) return {0.0f, 1.0f, 0.0f, 0.0f};  // upside down: half turn about x
  // {1 + a_z, a_y, -a_x, 0} normalised; for a unit a its norm is
  // sqrt(2 (1 + a_z)), so this is the half-angle form w = sqrt((1 + a_z) / 2),
  // k = 1 / (2 w). That form is unit only when |a| = 1 exactly: within a few
  // hundred ulps of a = -z, float's 1 + a_z has lost the digits that make it so
  // (pipeline_fuzz: |q| = 1.005 from an upside-down start at 150 m/s^2).
  const float k = 1.0f / std::sqrt(one_plus_z * one_plus_z + a.x * a.x + a.y * a.y);
  return {one_plus_z * k, a.y * k, -a.x * k, 0.0f};
}

/// How far, in sampling intervals, integrating each rate over the interval
/// before its sample puts the attitude ahead of the sensors' instant where the
/// rate changes: the sum of w_k dt is the integral of w shifted by dt / 2 (the
/// rectangle rule at the interval's end instead of its midpoint). Exact for a
/// steady rate, whose constant offset the inclination correction removes.
constexpr float kEndpointLeadPeriods = 0.5f;

}  // namespace

AttitudeFilter::AttitudeFilter(const AttitudeFilterSettings& settings) : settings_(settings) {
  configure_coefficients();
  reset(false);
}

void AttitudeFilter::set_sample_period(float dt_s) {
  if (!(dt_s > 0.0f)) return;
  dt_s_ = dt_s;
  configure_coefficients();
}

void AttitudeFilter::configure_coefficients() {
  const float dt = dt_s_;
  slow_every_ = 1;
  if (settings_.slow_loop_rate_hz > 0.0f) {
    slow_every_ = static_cast<int>(std::lround(1.0f / (dt * settings_.slow_loop_rate_hz)));
    if (slow_every_ < 1) slow_every_ = 1;
  }
  const float dt_slow = dt_slow_s_ = dt * static_cast<float>(slow_every_);
  const bool was = initialised_;
  // Butterworth2::configure resets the filter; keep the present value when
  // running so that a rate change does not throw away the attitude.
  const Vec3 acc_keep = accel_lp_.value();
  accel_lp_.configure(settings_.tau_accel_s, dt_slow);
  bias_lp_.configure(settings_.tau_accel_s, dt_slow);
  rest_gyro_lp_.configure(settings_.rest_filter_tau_s, dt);
  rest_accel_lp_.configure(settings_.rest_filter_tau_s, dt);
  const Vec3 rate_keep = rate_lp_.value();
  rate_lp_.configure(settings_.tau_accel_s, dt);
  if (was) {
    accel_lp_.update(acc_keep);
    rate_lp_.update(rate_keep);
  }

  k_mag_ = 1.0f - std::exp(-dt_slow / settings_.tau_mag_s);
  k_mag_ref_ = 1.0f - std::exp(-dt_slow / settings_.mag_ref_tau_s);
  mag_norm_lp_.configure(settings_.mag_current_tau_s, dt_slow);
  mag_dip_lp_.configure(settings_.mag_current_tau_s, dt_slow);

  const float sigma_init = settings_.bias_sigma_init_dps * kDegToRad;
  p_init_ = sigma_init * sigma_init;
  p_process_ = p_init_ * dt_slow / settings_.bias_forgetting_time_s;
  // Sigmas are for one second's worth of observations: the variance of one
  // slow-loop observation scales with the number of them in a second.
  const auto per_update = [dt_slow](float sigma_dps) {
    const float s = sigma_dps * kDegToRad;
    return s * s / dt_slow;
  };
  r_motion_ = per_update(settings_.bias_sigma_motion_dps);
  r_rest_ = per_update(settings_.bias_sigma_rest_dps);
  bias_clip_rps_ = settings_.bias_clip_dps * kDegToRad;
  rest_th_gyro_sq_ = settings_.rest_threshold_gyro_dps * kDegToRad;
  rest_th_gyro_sq_ *= rest_th_gyro_sq_;
  rest_th_accel_sq_ = settings_.rest_threshold_accel_mps2 * settings_.rest_threshold_accel_mps2;
}

void AttitudeFilter::reset(bool keep_bias) {
  q_gyro_ = Quat::identity();
  q_incl_ = Quat::identity();
  q6_ = Quat::identity();
  rate_rps_ = Vec3{};
  heading_c_ = 1.0f;
  heading_s_ = 0.0f;
  initialised_ = false;
  accel_lp_.reset();
  bias_lp_.reset();
  rest_gyro_lp_.reset();
  rate_lp_.reset();
  rest_accel_lp_.reset();
  rest_time_s_ = 0.0f;
  rest_ = false;
  slow_count_ = 0;
  accel_e_err_ = accel_i_sum_ = Vec3{};
  accel_count_ = 0;
  mag_pending_ = false;
  if (!keep_bias) {
    bias_rps_ = Vec3{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) P_[i][j] = i == j ? p_init_ : 0.0f;
  }
  k_mag_init_ = 1.0f;
  mag_norm_lp_.reset();
  mag_dip_lp_.reset();
  mag_ref_norm_ut_ = mag_ref_dip_rad_ = 0.0f;
  mag_cand_norm_ut_ = mag_cand_dip_rad_ = mag_cand_time_s_ = 0.0f;
  mag_undisturbed_time_s_ = 0.0f;
  mag_disturbed_ = false;
  mag_seen_ = false;
}

void AttitudeFilter::update(const Vec3& gyro_rps, const Vec3& accel_mps2, const Vec3* mag_ut,
                            float dt_s) {
  update_rest(gyro_rps, accel_mps2);
  const Vec3 rate_rps = gyro_rps - bias_rps_;
  if (initialised_) q_gyro_ = integrate_rate(q_gyro_, rate_rps, dt_s);
  rate_rps_ = rate_rps;
  rate_lp_.update(rate_rps);
  last_dt_s_ = dt_s;
  // The fast loop only moves the accelerometer into I; its low-pass (a time
  // constant of seconds) and every correction run in the slow loop on the
  // mean of the samples since its last run.
  if (accel_mps2.norm_sq() >= kMinVectorNorm) {
    accel_i_sum_ += q_gyro_.rotate(accel_mps2);
    ++accel_count_;
  }
  if (KINEMA_WITH_MAG && mag_ut != nullptr && settings_.use_magnetometer) {
    last_mag_ut_ = *mag_ut;
    mag_pending_ = true;
  }
  if (++slow_count_ >= slow_every_ || !initialised_) update_slow_loop(rate_rps.norm());
  q6_ = q_incl_ * q_gyro_;
  initialised_ = true;
}

void AttitudeFilter::update_slow_loop(float gyro_norm_rps) {
  if (accel_count_ > 0) {
    const Vec3 accel_i_mean = accel_i_sum_ * (1.0f / static_cast<float>(accel_count_));
    accel_block_norm_mps2_ = accel_i_mean.norm();
    update_accel(accel_i_mean);
  }
  update_bias();
  if (KINEMA_WITH_MAG && mag_pending_) update_mag(last_mag_ut_, gyro_norm_rps);
  mag_pending_ = false;
  accel_e_err_ = Vec3{};
  accel_i_sum_ = Vec3{};
  accel_count_ = 0;
  slow_count_ = 0;
}

void AttitudeFilter::update_without_gyro(const Vec3& accel_mps2, const Vec3* mag_ut, float dt_s) {
  bias_observable_ = false;
  update(bias_rps_, accel_mps2, mag_ut, dt_s);  // zero bias-corrected rate
  bias_observable_ = true;
}

void AttitudeFilter::update_rest(const Vec3& gyro_rps, const Vec3& accel_mps2) {
  const Vec3 gyro_lp = rest_gyro_lp_.update(gyro_rps);
  const Vec3 accel_lp = rest_accel_lp_.update(accel_mps2);
  // A steady rotation keeps the gyroscope close to its low-pass too; a rate no
  // bias could explain is motion (VQF, rest detection), or it would be learnt
  // as bias.
  const bool rate_is_bias_sized = std::fabs(gyro_lp.x) <= bias_clip_rps_ &&
                                  std::fabs(gyro_lp.y) <= bias_clip_rps_ &&
                                  std::fabs(gyro_lp.z) <= bias_clip_rps_;
  const bool still = rate_is_bias_sized &&
                     (gyro_rps - gyro_lp).norm_sq() < rest_th_gyro_sq_ &&
                     (accel_mps2 - accel_lp).norm_sq() < rest_th_accel_sq_;
  if (still) {
    rest_time_s_ += dt_s_;
    rest_ = rest_time_s_ >= settings_.rest_min_time_s;
  } else {
    rest_time_s_ = 0.0f;
    rest_ = false;
  }
}

void AttitudeFilter::update_accel(const Vec3& accel_i) {
  const Vec3 accel_i_lp = accel_lp_.update(accel_i);
  const Vec3 accel_e = q_incl_.rotate(accel_i_lp).normalized();
  if (accel_e.norm_sq() < kMinVectorNorm) return;
  // The low-pass sets the time constant, so the whole remaining inclination
  // error is corrected each sample (VQF, section 3.2).
  q_incl_ = fast::renormalize(rotation_to_up(accel_e) * q_incl_);
  q6_ = q_incl_ * q_gyro_;
  accel_e_err_ = accel_e;
}

void AttitudeFilter::update_bias() {
  if (!bias_observable_) return;
  const bool use_rest = rest_ && settings_.rest_bias_estimation;
  // High linear acceleration: the inclination correction then carries more
  // motion than bias, so it does not feed the bias estimate.
  const bool accel_quiet = settings_.bias_accel_reject_mps2 <= 0.0f ||
                           std::fabs(accel_block_norm_mps2_ - kStandardGravity_mps2) <=
                               settings_.bias_accel_reject_mps2;
  const bool use_motion =
      !rest_ && settings_.motion_bias_estimation && accel_lp_.settled() && accel_quiet;
  // Rotation body -> E of the 6-axis attitude, rows R[i].
  const Rows R = rotation_rows(q6_);
  const Vec3& r0 = R.r0;
  const Vec3& r1 = R.r1;
  const Vec3 bias_e{r0.dot(bias_rps_), r1.dot(bias_rps_), 0.0f};
  const Vec3 bias_e_lp = bias_lp_.update(bias_e);

  for (int i = 0; i < 3; ++i) P_[i][i] += p_process_;
  if (!use_rest && !use_motion) return;

  if (use_rest) {
    // Direct observation of all three axes: e = gyro_lp - b, H = I.
    const Vec3 e = rest_gyro_lp_.value() - bias_rps_;
    // S = P + rI; K = P S^-1 (3x3 symmetric inverse by cofactors).
    float S[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) S[i][j] = P_[i][j] + (i == j ? r_rest_ : 0.0f);
    const float c00 = S[1][1] * S[2][2] - S[1][2] * S[2][1];
    const float c01 = S[1][2] * S[2][0] - S[1][0] * S[2][2];
    const float c02 = S[1][0] * S[2][1] - S[1][1] * S[2][0];
    const float det = S[0][0] * c00 + S[0][1] * c01 + S[0][2] * c02;
    if (!(std::fabs(det) > 0.0f)) return;
    const float inv_det = 1.0f / det;
    float Si[3][3] = {
        {c00 * inv_det, (S[0][2] * S[2][1] - S[0][1] * S[2][2]) * inv_det,
         (S[0][1] * S[1][2] - S[0][2] * S[1][1]) * inv_det},
        {c01 * inv_det, (S[0][0] * S[2][2] - S[0][2] * S[2][0]) * inv_det,
         (S[0][2] * S[1][0] - S[0][0] * S[1][2]) * inv_det},
        {c02 * inv_det, (S[0][1] * S[2][0] - S[0][0] * S[2][1]) * inv_det,
         (S[0][0] * S[1][1] - S[0][1] * S[1][0]) * inv_det}};
    float K[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        K[i][j] = P_[i][0] * Si[0][j] + P_[i][1] * Si[1][j] + P_[i][2] * Si[2][j];
    const float ev[3] = {e.x, e.y, e.z};
    float db[3];
    for (int i = 0; i < 3; ++i) db[i] = K[i][0] * ev[0] + K[i][1] * ev[1] + K[i][2] * ev[2];
    bias_rps_ += Vec3{db[0], db[1], db[2]};
    float KP[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        KP[i][j] = K[i][0] * P_[0][j] + K[i][1] * P_[1][j] + K[i][2] * P_[2][j];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) P_[i][j] -= KP[i][j];
  } else {
    // In motion the inclination correction is the drift of the attitude the
    // bias error causes, seen through the accel low-pass; adding the same
    // low-pass of R*b gives a delay-matched observation of R*b in the two
    // horizontal axes (VQF, section 3.4). H = rows 0,1 of R. The slow loop
    // sees the corrections of all samples since its last run.
    const float inv_span_s = 1.0f / (static_cast<float>(slow_count_ > 0 ? slow_count_ : 1) * dt_s_);
    const float y0 = -accel_e_err_.y * inv_span_s + bias_e_lp.x;
    const float y1 = accel_e_err_.x * inv_span_s + bias_e_lp.y;
    const float e[2] = {y0 - bias_e.x, y1 - bias_e.y};
    const float H[2][3] = {{r0.x, r0.y, r0.z}, {r1.x, r1.y, r1.z}};
    float PHt[3][2];
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 2; ++k)
        PHt[i][k] = P_[i][0] * H[k][0] + P_[i][1] * H[k][1] + P_[i][2] * H[k][2];
    float S[2][2];
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        S[a][b] = H[a][0] * PHt[0][b] + H[a][1] * PHt[1][b] + H[a][2] * PHt[2][b] +
                  (a == b ? r_motion_ : 0.0f);
    const float det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
    if (!(std::fabs(det) > 0.0f)) return;
    const float inv_det = 1.0f / det;
    const float Si[2][2] = {{S[1][1] * inv_det, -S[0][1] * inv_det},
                            {-S[1][0] * inv_det, S[0][0] * inv_det}};
    float K[3][2];
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 2; ++k) K[i][k] = PHt[i][0] * Si[0][k] + PHt[i][1] * Si[1][k];
    bias_rps_ += Vec3{K[0][0] * e[0] + K[0][1] * e[1], K[1][0] * e[0] + K[1][1] * e[1],
                      K[2][0] * e[0] + K[2][1] * e[1]};
    // P -= K H P = K (P H^T)^T
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) P_[i][j] -= K[i][0] * PHt[j][0] + K[i][1] * PHt[j][1];
  }
  // Keep the estimate and its uncertainty believable.
  const auto clip = [this](float v) {
    return v > bias_clip_rps_ ? bias_clip_rps_ : (v < -bias_clip_rps_ ? -bias_clip_rps_ : v);
  };
  bias_rps_ = {clip(bias_rps_.x), clip(bias_rps_.y), clip(bias_rps_.z)};
  for (int i = 0; i < 3; ++i)
    if (P_[i][i] > p_init_) P_[i][i] = p_init_;
}

void AttitudeFilter::update_mag(const Vec3& mag_ut, float gyro_norm_rps) {
  const Rows R = rotation_rows(q6_);
  const Vec3 mag_e{R.r0.dot(mag_ut), R.r1.dot(mag_ut), R.r2.dot(mag_ut)};
  const float norm_ut = mag_e.norm();
  if (norm_ut < kMinVectorNorm) return;
  // Dip: angle of the field below the horizon (positive in the northern hemisphere).
  const float dip_rad = -fast::asin(mag_e.z / norm_ut);
  const float norm_lp = mag_norm_lp_.update(norm_ut);
  const float dip_lp = mag_dip_lp_.update(dip_rad);
  const float dip_th_rad = settings_.mag_dip_threshold_deg * kDegToRad;

  if (!mag_seen_) {
    mag_seen_ = true;
    mag_ref_norm_ut_ = mag_cand_norm_ut_ = norm_lp;
    mag_ref_dip_rad_ = mag_cand_dip_rad_ = dip_lp;
  }
  const auto matches = [&](float ref_norm, float ref_dip) {
    return std::fabs(norm_lp - ref_norm) < settings_.mag_norm_threshold * ref_norm &&
           std::fabs(dip_lp - ref_dip) < dip_th_rad;
  };

  if (matches(mag_ref_norm_ut_, mag_ref_dip_rad_)) {
    mag_disturbed_ = false;
    mag_undisturbed_time_s_ += dt_slow_s_;
    mag_ref_norm_ut_ += k_mag_ref_ * (norm_lp - mag_ref_norm_ut_);
    mag_ref_dip_rad_ += k_mag_ref_ * (dip_lp - mag_ref_dip_rad_);
    mag_cand_norm_ut_ = norm_lp;
    mag_cand_dip_rad_ = dip_lp;
    mag_cand_time_s_ = 0.0f;
  } else {
    mag_disturbed_ = true;
    mag_undisturbed_time_s_ = 0.0f;
    if (matches(mag_cand_norm_ut_, mag_cand_dip_rad_)) {
      mag_cand_norm_ut_ += k_mag_ref_ * (norm_lp - mag_cand_norm_ut_);
      mag_cand_dip_rad_ += k_mag_ref_ * (dip_lp - mag_cand_dip_rad_);
      if (gyro_norm_rps >= settings_.mag_new_min_gyro_dps * kDegToRad) mag_cand_time_s_ += dt_slow_s_;
      if (mag_cand_time_s_ >= settings_.mag_new_time_s) {
        // A field that stayed the same from many directions is the new normal.
        mag_ref_norm_ut_ = mag_cand_norm_ut_;
        mag_ref_dip_rad_ = mag_cand_dip_rad_;
        mag_disturbed_ = false;
        mag_undisturbed_time_s_ = settings_.mag_min_undisturbed_time_s;
      }
    } else {
      mag_cand_norm_ut_ = norm_lp;
      mag_cand_dip_rad_ = dip_lp;
      mag_cand_time_s_ = 0.0f;
    }
  }

  const bool first = k_mag_init_ > 0.0f;
  if (!first && (mag_disturbed_ || mag_undisturbed_time_s_ < settings_.mag_min_undisturbed_time_s))
    return;
  // Heading error without trigonometry of the heading itself: rotate the
  // field's horizontal part by -heading (full-angle cos/sin from the stored
  // half-angle ones) and take its azimuth.
  const float cos_h = heading_c_ * heading_c_ - heading_s_ * heading_s_;
  const float sin_h = 2.0f * heading_c_ * heading_s_;
  const float err_sin = mag_e.x * cos_h - mag_e.y * sin_h;
  const float err_cos = mag_e.y * cos_h + mag_e.x * sin_h;
  float k = k_mag_;
  float err_rad;
  if (first) {
    // Average the first samples (gains 1, 1/2, 1/3, ...) until that is slower
    // than the regular gain: the heading is known from the first sample on.
    if (k_mag_init_ > k) k = k_mag_init_;
    k_mag_init_ = k_mag_init_ / (k_mag_init_ + 1.0f);
    if (k_mag_init_ < k_mag_) k_mag_init_ = 0.0f;
    err_rad = std::atan2(err_sin, err_cos);
  } else {
    err_rad = fast::atan2(err_sin, err_cos);
  }
  // Turn the half-angle (cos, sin) pair by k * err / 2.
  const float half_step_rad = 0.5f * k * err_rad;
  const float c = std::fabs(half_step_rad) < kSeriesHalfAngle_rad
                      ? 1.0f - 0.5f * half_step_rad * half_step_rad
                      : std::cos(half_step_rad);
  const float s = std::fabs(half_step_rad) < kSeriesHalfAngle_rad ? half_step_rad
                                                                   : std::sin(half_step_rad);
  const float hc = heading_c_ * c - heading_s_ * s;
  const float hs = heading_s_ * c + heading_c_ * s;
  const float renorm = 1.5f - 0.5f * (hc * hc + hs * hs);
  heading_c_ = hc * renorm;
  heading_s_ = hs * renorm;
}

Quat AttitudeFilter::quaternion_6d() const {
  const float half_lead_s = 0.5f * settings_.latency_compensation_periods * dt_s_;
  if (!(half_lead_s > 0.0f)) return q6_;
  return carried(q6_, rate_rps_ * half_lead_s);
}

Quat AttitudeFilter::with_heading(const Quat& q6) const {
  if (!settings_.use_magnetometer || !mag_seen_) return q6;
  return Quat{heading_c_, 0.0f, 0.0f, heading_s_} * q6;
}

Quat AttitudeFilter::quaternion() const { return with_heading(quaternion_6d()); }

Quat AttitudeFilter::quaternion_at_sample() const {
  // Only the rate's part above the inclination correction's bandwidth leaves
  // the integration's lead; the correction has taken out the slower part's.
  const Vec3 fast_rps = rate_rps_ - rate_lp_.value();
  return with_heading(carried(q6_, fast_rps * (-0.5f * kEndpointLeadPeriods * last_dt_s_)));
}

float AttitudeFilter::heading_rad() const { return 2.0f * std::atan2(heading_s_, heading_c_); }

float AttitudeFilter::bias_sigma_rps() const {
  float p = P_[0][0];
  if (P_[1][1] > p) p = P_[1][1];
  if (P_[2][2] > p) p = P_[2][2];
  return std::sqrt(p);
}

}  // namespace kinema
