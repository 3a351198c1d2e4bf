// kinema — attitude fusion: gyroscope integration corrected toward gravity and
// magnetic north, with online gyroscope-bias estimation, rest detection and
// rejection of magnetic disturbances.
//
// Structure (after Laidig & Seel, "VQF", Information Fusion 91, 2023, and the
// seed document's "Sensor Fusion Basics"): three factors make the attitude,
//   q = rotz(heading_rad) * q_incl * q_gyro
// q_gyro integrates the bias-corrected gyroscope into a quasi-inertial frame
// I; the accelerometer is low-passed in I (so linear accelerations average out
// without lagging the attitude) and q_incl turns that filtered vector to "up";
// the magnetometer's horizontal direction in that frame drives heading_rad.
// The bias is a 3-state Kalman filter fed at rest by the low-passed gyroscope
// and in motion by the inclination corrections.
//
// Core rules: float state, fixed size, no heap, no exceptions, O(1) per sample.
#pragma once
#include <cstdint>

#include "engine/lowpass.hpp"
#include "engine/quaternion.hpp"
#include "engine/vec3.hpp"

namespace kinema {

/// Every tunable of the filter, SI units unless the name says otherwise.
struct AttitudeFilterSettings {
  /// Use the magnetometer when a sample carries one (false: 6-axis "game
  /// rotation vector" mode, heading free). Default true.
  bool use_magnetometer = true;

  /// Time constant of the accelerometer low-pass that sets how fast the
  /// inclination follows gravity, s; the rate through a low-pass of the same
  /// time constant is the part the inclination correction follows
  /// (quaternion_at_sample()). Default 3.0.
  float tau_accel_s = 3.0f;
  /// Time constant of the heading correction toward magnetic north, s. Slow
  /// enough to average out field errors that change with the device's
  /// orientation (uncalibrated soft iron), fast enough to recover from a
  /// disturbance that slipped through. Default 15.
  float tau_mag_s = 15.0f;

  /// The attitude reported for a sample (quaternion()) is carried forward
  /// along the present rotation rate by this many sample periods, to make up
  /// for the latency of the gyroscope's output (its digital low-pass and
  /// sampling delay) behind the instant the sample is stamped with. 0 reports
  /// the integrated attitude as it is. Measured on BROAD (see README,
  /// "Attitude accuracy"): half a period. The sample's own accelerometer lags
  /// its stamp the same way, so gravity is taken out of it with the attitude
  /// before this carry (quaternion_at_sample()). Default 0.5.
  float latency_compensation_periods = 0.5f;

  /// Rate of the slow loop, Hz: the bias estimate and the magnetometer
  /// heading change over tens of seconds, so they run on the corrections
  /// collected since their last run, not on every sample (at most the IMU
  /// rate; 0 = every sample). Default 50.
  float slow_loop_rate_hz = 50.0f;

  // --- gyroscope bias -------------------------------------------------------
  /// Estimate the bias while moving, from the inclination corrections. Default true.
  bool motion_bias_estimation = true;
  /// Estimate the bias at rest, from the low-passed gyroscope. Default true.
  bool rest_bias_estimation = true;
  /// Standard deviation of the initial bias uncertainty, deg/s. Default 0.5.
  float bias_sigma_init_dps = 0.5f;
  /// Time in which the bias uncertainty grows back to bias_sigma_init_dps when
  /// nothing observes it (process noise of the bias random walk), s. Default 100.
  float bias_forgetting_time_s = 100.0f;
  /// Largest bias magnitude believed per axis, deg/s. Default 2.0.
  float bias_clip_dps = 2.0f;
  /// Measurement noise of the in-motion bias observation (for one second of
  /// observations), deg/s. Inclination corrections also carry what the
  /// low-pass left of linear accelerations, so this is large. Default 4.
  float bias_sigma_motion_dps = 4.0f;
  /// The in-motion bias estimate skips slow-loop blocks whose mean
  /// acceleration differs from gravity by more than this, m/s^2 (high linear
  /// acceleration); 0 = never skip. On BROAD 1..6 m/s^2 all give the same
  /// figures within 0.01 deg; it protects the bias during running and jumps.
  /// Default 3.
  float bias_accel_reject_mps2 = 3.0f;
  /// Measurement noise of the at-rest bias observation, deg/s. Default 0.03.
  float bias_sigma_rest_dps = 0.03f;

  // --- rest detection -------------------------------------------------------
  /// Time the signals must stay within the thresholds to declare rest, s. Default 1.5.
  float rest_min_time_s = 1.5f;
  /// Time constant of the low-pass the deviations are measured against, s. Default 0.5.
  float rest_filter_tau_s = 0.5f;
  /// Largest gyroscope deviation from its low-pass at rest, deg/s. Default 2.0.
  float rest_threshold_gyro_dps = 2.0f;
  /// Largest accelerometer deviation from its low-pass at rest, m/s^2. Default 0.5.
  float rest_threshold_accel_mps2 = 0.5f;

  // --- magnetic disturbance rejection ---------------------------------------
  /// Time constant of the low-pass on the field's norm and dip, s. Default 0.05.
  float mag_current_tau_s = 0.05f;
  /// Time constant with which the reference norm and dip follow an
  /// undisturbed field, s. Default 20.
  float mag_ref_tau_s = 20.0f;
  /// Largest relative deviation of the field norm from the reference. Default 0.1.
  float mag_norm_threshold = 0.1f;
  /// Largest deviation of the dip angle from the reference, deg. Default 10.
  float mag_dip_threshold_deg = 10.0f;
  /// Time a new, steady field must be seen (while turning) to become the
  /// reference, s. Default 20.
  float mag_new_time_s = 20.0f;
  /// Same, for the very first reference, s. Default 5.
  float mag_new_first_time_s = 5.0f;
  /// Rotation rate above which time counts toward accepting a new field, deg/s.
  /// A field that stays the same while the device turns is homogeneous; one
  /// carried with the device (a magnet attached to it) is not. Default 20.
  float mag_new_min_gyro_dps = 20.0f;
  /// Undisturbed time needed before corrections resume after a disturbance, s. Default 0.5.
  float mag_min_undisturbed_time_s = 0.5f;
};

class AttitudeFilter {
 public:
  explicit AttitudeFilter(const AttitudeFilterSettings& settings = {});

  /// Sets the nominal sample period of the IMU; recomputes filter coefficients
  /// without touching the attitude. Call before the first update.
  void set_sample_period(float dt_s);
  float sample_period_s() const { return dt_s_; }

  /// One IMU sample. `dt_s` is the time since the previous sample (the
  /// gyroscope is integrated over it); `mag_ut` may be null.
  void update(const Vec3& gyro_rps, const Vec3& accel_mps2, const Vec3* mag_ut, float dt_s);
  /// Accelerometer-only devices: the inclination follows the low-passed
  /// accelerometer and no bias is estimated (nothing observes it).
  void update_without_gyro(const Vec3& accel_mps2, const Vec3* mag_ut, float dt_s);

  /// Back to the initial state (attitude unknown, bias kept if keep_bias).
  void reset(bool keep_bias = true);

  /// Device -> ENU attitude at the sample's time stamp: 9-axis when the
  /// magnetometer is used, else 6-axis. The integrated attitude carried
  /// forward by latency_compensation_periods along the present rate, because
  /// the gyroscope's output lags its stamp: this is the attitude to report
  /// (what an optical reference sees at that stamp; README, "Attitude
  /// accuracy"). Always a unit quaternion: the carry is a rotation of
  /// 2 atan(|w| lead / 2), which is |w| lead to third order and stays below a
  /// half turn when |w| times the period is large (a fast spin at a low rate).
  Quat quaternion() const;
  /// Device -> world attitude without magnetometer heading (game rotation
  /// vector), carried forward as quaternion().
  Quat quaternion_6d() const;
  /// Device -> ENU attitude the sample's own accelerometer reading was taken
  /// in (heading as quaternion()): the one to take gravity out of that
  /// reading with. The accelerometer lags its stamp like the gyroscope (same
  /// chip, same sampling and digital low-pass), so it has no forward carry;
  /// with it, a turn at |w| would leave a spurious linear acceleration of
  /// g |w| dt latency_compensation_periods (0.39 m/s^2 at 1 rad/s and 12.5
  /// Hz). And integrating each rate over the interval before its sample puts
  /// the attitude half an interval ahead wherever the rate changes (exact at a
  /// steady rate), so it is carried back by that along the rate's part faster
  /// than the inclination correction (the rate less its low-pass over
  /// tau_accel_s): a device rocked at 1 Hz would read g |w| dt / 2 otherwise.
  /// A unit quaternion, carried back as quaternion() is carried forward.
  Quat quaternion_at_sample() const;
  Vec3 bias_rps() const { return bias_rps_; }
  /// Standard deviation of the bias estimate (largest axis), rad/s.
  float bias_sigma_rps() const;
  bool at_rest() const { return rest_; }
  /// How long the signals have been still (counts before rest is declared), s.
  float still_time_s() const { return rest_time_s_; }
  bool mag_disturbed() const { return mag_disturbed_; }
  /// Heading correction angle (rotation about world z), rad.
  float heading_rad() const;
  bool initialised() const { return initialised_; }
  const AttitudeFilterSettings& settings() const { return settings_; }

 private:
  void update_rest(const Vec3& gyro_rps, const Vec3& accel_mps2);
  void update_accel(const Vec3& accel_i_mps2);
  void update_slow_loop(float gyro_norm_rps);
  void update_bias();
  void update_mag(const Vec3& mag_ut, float gyro_norm_rps);
  void configure_coefficients();
  /// q6 turned by the magnetometer heading when it is in use.
  Quat with_heading(const Quat& q6) const;

  AttitudeFilterSettings settings_;
  float dt_s_ = 0.01f;
  float dt_slow_s_ = 0.01f;  ///< period of the slow loop
  int slow_every_ = 1;       ///< IMU samples per slow-loop run
  int slow_count_ = 0;       ///< samples since the last run
  Vec3 accel_i_sum_;         ///< accelerometer in I, summed since then
  int accel_count_ = 0;
  float accel_block_norm_mps2_ = 0.0f;  ///< |mean accel| of the last slow-loop block
  Vec3 accel_e_err_;         ///< the slow loop's last inclination error (before correction)
  Vec3 last_mag_ut_;
  bool mag_pending_ = false;

  // attitude factors
  Quat q_gyro_, q_incl_;
  Quat q6_;  ///< q_incl_ * q_gyro_, formed once per sample
  Vec3 rate_rps_;  ///< latest bias-corrected rate, for the latency compensation
  float last_dt_s_ = 0.0f;  ///< the interval the latest rate was integrated over, s
  /// cos and sin of half the heading: the heading factor is the quaternion
  /// [heading_c_, 0, 0, heading_s_], so no trigonometry is needed per sample.
  float heading_c_ = 1.0f, heading_s_ = 0.0f;
  bool initialised_ = false;
  Butterworth2 accel_lp_;
  /// The rate through the accelerometer's low-pass (tau_accel_s): the part
  /// slow enough for the inclination correction to follow.
  Butterworth2 rate_lp_;

  // bias Kalman filter (rad/s), P as a symmetric 3x3
  Vec3 bias_rps_;
  float P_[3][3] = {};
  Butterworth2 bias_lp_;  ///< R * bias through the accel low-pass, for a delay-matched measurement
  float p_init_ = 0.0f, p_process_ = 0.0f;
  float r_motion_ = 0.0f, r_rest_ = 0.0f;
  float bias_clip_rps_ = 0.0f;

  // rest detection
  Butterworth2 rest_gyro_lp_, rest_accel_lp_;
  float rest_time_s_ = 0.0f;
  bool rest_ = false;
  float rest_th_gyro_sq_ = 0.0f, rest_th_accel_sq_ = 0.0f;

  // magnetometer
  float k_mag_ = 0.0f;
  float k_mag_init_ = 1.0f;  ///< averaging gain for the first samples (1, 1/2, 1/3, ...)
  Lowpass1 mag_norm_lp_, mag_dip_lp_;
  float mag_ref_norm_ut_ = 0.0f, mag_ref_dip_rad_ = 0.0f;
  float mag_cand_norm_ut_ = 0.0f, mag_cand_dip_rad_ = 0.0f, mag_cand_time_s_ = 0.0f;
  float mag_undisturbed_time_s_ = 0.0f;
  float k_mag_ref_ = 0.0f;
  bool mag_disturbed_ = false;
  bool mag_seen_ = false;
  bool bias_observable_ = true;  ///< false while fed without a gyroscope
};

}  // namespace kinema
