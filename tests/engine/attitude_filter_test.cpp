// Tests of engine/attitude_filter on synthetic, exactly known motions: bias
// estimation at rest, initial inclination and heading, 6-axis mode, gyroscope
// integration, magnetic disturbance rejection, reset and accelerometer-only
// input.
#include "engine/attitude_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/attitude.hpp"
#include "tests/engine/test_samples.hpp"

namespace kinema {
namespace {

using test::attitude_error;
using test::still_sample;
using test::to_us;

constexpr double kRate_hz = 100.0;
constexpr float kDt_s = static_cast<float>(1.0 / kRate_hz);
constexpr int64_t kPeriod_us = static_cast<int64_t>(1e6 / kRate_hz);

/// A gyroscope bias of the order of a consumer MEMS part (~1 deg/s per axis).
constexpr Vec3 kGyroBias_rps{0.01f, -0.02f, 0.015f};
/// Heading used for "device lying on a table": device y 40 deg west of north.
constexpr float kTableYaw_deg = 40.0f;

Quat yaw_quat(float yaw_deg) { return Quat::from_axis_angle(test::kUp, yaw_deg * kRadPerDeg); }

/// Feeds one sample with its magnetometer when the sample has one.
void feed(AttitudeFilter& f, const ImuSample& s, float dt_s = kDt_s) {
  f.update(s.gyro_rps, s.accel_mps2, s.has_mag ? &s.mag_ut : nullptr, dt_s);
}

AttitudeFilter make_filter(const AttitudeFilterSettings& settings = {}) {
  AttitudeFilter f(settings);
  f.set_sample_period(kDt_s);
  return f;
}

TEST(AttitudeFilter, StaticBiasConvergesAndDeviceStaysLevel) {
  constexpr double kRun_s = 60.0;
  constexpr float kBiasTolerance_rps = 0.001f;
  constexpr double kLevelTolerance_deg = 0.5;
  // Before the bias is known the uncorrected 0.02 rad/s drift tilts the
  // attitude until rest is declared (rest_min_time_s) and the rest update has
  // absorbed the bias; only then does "level" hold to the tolerance.
  constexpr double kSettle_s = 5.0;

  AttitudeFilter f = make_filter();
  const Quat truth = yaw_quat(kTableYaw_deg);
  double worst_incl_9d_deg = 0.0, worst_incl_6d_deg = 0.0;
  for (int64_t t_us = 0; t_us <= to_us(kRun_s); t_us += kPeriod_us) {
    feed(f, still_sample(t_us, truth, kGyroBias_rps));
    if (t_us < to_us(kSettle_s)) continue;
    worst_incl_9d_deg = std::fmax(worst_incl_9d_deg, attitude_error(f.quaternion(), truth).inclination_deg);
    worst_incl_6d_deg = std::fmax(worst_incl_6d_deg, attitude_error(f.quaternion_6d(), truth).inclination_deg);
  }
  EXPECT_NEAR(f.bias_rps().x, kGyroBias_rps.x, kBiasTolerance_rps);
  EXPECT_NEAR(f.bias_rps().y, kGyroBias_rps.y, kBiasTolerance_rps);
  EXPECT_NEAR(f.bias_rps().z, kGyroBias_rps.z, kBiasTolerance_rps);
  EXPECT_TRUE(f.at_rest());
  EXPECT_LT(worst_incl_9d_deg, kLevelTolerance_deg);
  EXPECT_LT(worst_incl_6d_deg, kLevelTolerance_deg);
}

TEST(AttitudeFilter, TiltedStartGivesTheInclinationOnTheFirstSample) {
  constexpr double kTolerance_deg = 0.01;
  const Quat truth = yaw_quat(kTableYaw_deg) * Quat::from_axis_angle({1, 0, 0}, 30.0f * kRadPerDeg) *
                     Quat::from_axis_angle({0, 1, 0}, -50.0f * kRadPerDeg);
  const ImuSample s = still_sample(0, truth);
  AttitudeFilter f = make_filter();
  feed(f, s);
  ASSERT_TRUE(f.initialised());
  // The 6-axis attitude turns the measured gravity reaction onto world up ...
  const Vec3 up_measured = f.quaternion_6d().rotate(s.accel_mps2).normalized();
  EXPECT_LT(std::acos(std::fmin(1.0f, up_measured.dot(test::kUp))) * kDegPerRad, kTolerance_deg);
  // ... and so has the true inclination; the 9-axis one also the heading.
  EXPECT_LT(attitude_error(f.quaternion_6d(), truth).inclination_deg, kTolerance_deg);
  EXPECT_LT(attitude_error(f.quaternion(), truth).total_deg, kTolerance_deg);
}

TEST(AttitudeFilter, HeadingComesFromTheFirstMagnetometerSample) {
  constexpr float kEast_deg = 90.0f;
  constexpr float kTolerance_deg = 0.1f;
  // Flat, screen up, device y towards East: a -90 deg turn about Up.
  const Quat truth = yaw_quat(-kEast_deg);
  AttitudeFilter f = make_filter();
  feed(f, still_sample(0, truth));
  EXPECT_NEAR(android_orientation(f.quaternion()).azimuth_deg, kEast_deg, kTolerance_deg);
  EXPECT_NEAR(android_orientation(f.quaternion()).pitch_deg, 0.0f, kTolerance_deg);
  EXPECT_NEAR(android_orientation(f.quaternion()).roll_deg, 0.0f, kTolerance_deg);
}

TEST(AttitudeFilter, SixAxisModeIgnoresTheMagnetometer) {
  AttitudeFilterSettings six_axis;
  six_axis.use_magnetometer = false;
  AttitudeFilter with_mag = make_filter(six_axis);
  AttitudeFilter without_mag = make_filter(six_axis);
  constexpr int kSamples = 500;
  for (int i = 0; i < kSamples; ++i) {
    // A slow turn so that a magnetometer, if used, would have work to do.
    const float yaw_deg = 0.1f * static_cast<float>(i);
    test::RigidBodyReading r;
    r.q = yaw_quat(yaw_deg);
    r.rate_rps = {0.0f, 0.0f, 0.1f * kRadPerDeg * static_cast<float>(kRate_hz)};
    const ImuSample s = test::imu_sample(i * kPeriod_us, r);
    feed(with_mag, s);
    without_mag.update(s.gyro_rps, s.accel_mps2, nullptr, kDt_s);
    const Quat q = with_mag.quaternion(), q6 = with_mag.quaternion_6d(), q_ref = without_mag.quaternion();
    ASSERT_EQ(q.w, q6.w) << i;
    ASSERT_EQ(q.x, q6.x) << i;
    ASSERT_EQ(q.y, q6.y) << i;
    ASSERT_EQ(q.z, q6.z) << i;
    ASSERT_EQ(q.w, q_ref.w) << i;
    ASSERT_EQ(q.z, q_ref.z) << i;
  }
  EXPECT_FALSE(with_mag.mag_disturbed());
}

TEST(AttitudeFilter, ConstantRateIntegratesToAFullTurn) {
  constexpr float kRate_dps = 90.0f;
  constexpr double kTurn_s = 4.0;  // 360 deg
  // The exponential map is exact for a constant rate; what remains is float
  // rounding over 400 steps (~1e-4 deg), far inside this.
  constexpr double kTolerance_deg = 0.05;
  const Vec3 rate_rps{0.0f, 0.0f, kRate_dps * kRadPerDeg};
  // Ideal sensors have no output latency: report the integrated attitude as
  // it is instead of carrying it half a period ahead (0.45 deg at this rate).
  AttitudeFilterSettings no_lead;
  no_lead.latency_compensation_periods = 0.0f;
  AttitudeFilter f = make_filter(no_lead);
  double worst_9d_deg = 0.0, worst_6d_deg = 0.0;
  bool rest_seen = false;
  Quat truth;
  for (int64_t t_us = 0; t_us <= to_us(kTurn_s); t_us += kPeriod_us) {
    const double t_s = static_cast<double>(t_us) / test::kMicrosPerSecond;
    // Exact attitude: flat, device y north at t = 0, turning about Up.
    truth = yaw_quat(static_cast<float>(kRate_dps * t_s));
    test::RigidBodyReading r;
    r.q = truth;
    r.rate_rps = rate_rps;
    feed(f, test::imu_sample(t_us, r));
    rest_seen = rest_seen || f.at_rest();
    worst_9d_deg = std::fmax(worst_9d_deg, attitude_error(f.quaternion(), truth).total_deg);
    worst_6d_deg = std::fmax(worst_6d_deg, attitude_error(f.quaternion_6d(), truth).total_deg);
  }
  EXPECT_LT(worst_9d_deg, kTolerance_deg) << worst_9d_deg;
  EXPECT_LT(worst_6d_deg, kTolerance_deg);
  // After exactly one turn the attitude is back at the start.
  EXPECT_LT(attitude_error(f.quaternion_6d(), Quat::identity()).total_deg, kTolerance_deg);
  // Turning steadily is not rest: a constant rate must not be taken for bias.
  EXPECT_FALSE(rest_seen);
  EXPECT_LT(f.bias_rps().norm(), 1e-4f);
}

float norm(const Quat& q) { return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z); }

// The latency carry of a fast spin at a low rate (pipeline_fuzz: 40 rad/s at
// 50 Hz, 2 % long; 60 rad/s at 1 Hz, 15 times) is still a rotation: the
// attitudes reported and the gravity taken out of the accelerometer keep
// their lengths.
TEST(AttitudeFilter, AFastSpinAtALowRateStillReportsUnitQuaternions) {
  struct Case {
    float rate_hz, spin_rps;
  };
  for (const Case c : {Case{50.0f, 40.0f}, Case{1.0f, 60.0f}, Case{10000.0f, 69.0f}}) {
    SCOPED_TRACE(testing::Message() << c.rate_hz << " Hz, " << c.spin_rps << " rad/s");
    AttitudeFilter f;
    f.set_sample_period(1.0f / c.rate_hz);
    const Vec3 accel_mps2{0.0f, 0.0f, 9.81f};
    f.update(Vec3{}, accel_mps2, nullptr, 1.0f / c.rate_hz);
    for (int i = 0; i < 5; ++i) {
      f.update(Vec3{c.spin_rps, 0.0f, 0.0f}, accel_mps2, nullptr, 1.0f / c.rate_hz);
      EXPECT_NEAR(norm(f.quaternion()), 1.0f, 1e-5f);
      EXPECT_NEAR(norm(f.quaternion_6d()), 1.0f, 1e-5f);
      EXPECT_NEAR(norm(f.quaternion_at_sample()), 1.0f, 1e-5f);
      EXPECT_NEAR(gravity_in_device(f.quaternion_at_sample()).norm(), 9.80665f, 1e-3f);
    }
  }
}

// pipeline_fuzz: a device that starts upside down, within a few hundred
// float ulps of -z, had its inclination built from 1 + a_z with its digits
// gone: |q| = 1.005, and 0.9987 after the first rotation.
TEST(AttitudeFilter, AnUpsideDownStartIsAUnitQuaternion) {
  for (const float ay_mps2 : {0.0f, 0.01f, 0.1f, 0.24f, 1.0f}) {
    SCOPED_TRACE(ay_mps2);
    AttitudeFilter f;
    f.set_sample_period(0.01f);
    f.update(Vec3{}, Vec3{0.0f, ay_mps2, -150.97f}, nullptr, 0.01f);
    EXPECT_NEAR(norm(f.quaternion()), 1.0f, 1e-5f);
    EXPECT_NEAR(norm(f.quaternion_at_sample()), 1.0f, 1e-5f);
    // It reads the reaction to gravity along -z: the device's z is down.
    EXPECT_LT(gravity_in_device(f.quaternion()).z, -9.7f);
  }
}

/// Rest at a known heading, then a field that is not the Earth's for 10 s,
/// then the Earth's field again.
struct Disturbance {
  const char* name;
  float norm_factor;     ///< disturbed norm / Earth norm
  float heading_deg;     ///< rotation of the disturbed field about Up
  float dip_change_deg;  ///< dip of the disturbed field minus the Earth's
};

class MagneticDisturbance : public ::testing::TestWithParam<Disturbance> {};

TEST_P(MagneticDisturbance, HeadingHoldsAndTheDisturbanceIsFlagged) {
  constexpr double kBefore_s = 20.0, kDisturbed_s = 10.0, kAfter_s = 10.0;
  // mag_current_tau_s (0.05 s) low-passes norm and dip: allow a few tau to react.
  constexpr double kReaction_s = 0.3;
  constexpr double kHeadingTolerance_deg = 1.0;
  const Disturbance& d = GetParam();
  const float norm_ut = test::kEarthField_ut.norm() * d.norm_factor;
  const Vec3& earth = test::kEarthField_ut;
  const float earth_dip_rad = std::atan2(-earth.z, std::hypot(earth.x, earth.y));
  const float dip_rad = earth_dip_rad + d.dip_change_deg * kRadPerDeg;
  const Vec3 disturbed_ut = yaw_quat(d.heading_deg).rotate(
      Vec3{0.0f, norm_ut * std::cos(dip_rad), -norm_ut * std::sin(dip_rad)});

  AttitudeFilter f = make_filter();
  const Quat truth = yaw_quat(kTableYaw_deg);
  const double t_disturb_s = kBefore_s, t_clear_s = kBefore_s + kDisturbed_s;
  double worst_heading_deg = 0.0;
  bool flagged_throughout = true, flagged_after = false;
  for (int64_t t_us = 0; t_us <= to_us(t_clear_s + kAfter_s); t_us += kPeriod_us) {
    const double t_s = static_cast<double>(t_us) / test::kMicrosPerSecond;
    const bool disturbed = t_s >= t_disturb_s && t_s < t_clear_s;
    test::RigidBodyReading r;
    r.q = truth;
    r.field_ut = disturbed ? disturbed_ut : test::kEarthField_ut;
    feed(f, test::imu_sample(t_us, r));
    worst_heading_deg = std::fmax(worst_heading_deg, attitude_error(f.quaternion(), truth).heading_deg);
    if (disturbed && t_s >= t_disturb_s + kReaction_s) flagged_throughout = flagged_throughout && f.mag_disturbed();
    if (t_s >= t_clear_s + kReaction_s) flagged_after = flagged_after || f.mag_disturbed();
  }
  EXPECT_LT(worst_heading_deg, kHeadingTolerance_deg);
  EXPECT_TRUE(flagged_throughout);
  EXPECT_FALSE(flagged_after);
}

INSTANTIATE_TEST_SUITE_P(
    AttitudeFilter, MagneticDisturbance,
    ::testing::Values(Disturbance{"norm_x1_5", 1.5f, 0.0f, 0.0f},
                      Disturbance{"rotated_60_dip_minus_30", 1.0f, 60.0f, -30.0f}),
    [](const ::testing::TestParamInfo<Disturbance>& info) { return std::string(info.param.name); });

TEST(AttitudeFilter, ResetKeepsTheBiasUnlessAskedNotTo) {
  constexpr double kRun_s = 20.0;
  AttitudeFilter f = make_filter();
  for (int64_t t_us = 0; t_us <= to_us(kRun_s); t_us += kPeriod_us)
    feed(f, still_sample(t_us, Quat::identity(), kGyroBias_rps));
  const Vec3 learnt_rps = f.bias_rps();
  ASSERT_GT(learnt_rps.norm(), 0.5f * kGyroBias_rps.norm());  // something was learnt

  f.reset(true);
  EXPECT_FALSE(f.initialised());
  EXPECT_FALSE(f.at_rest());
  EXPECT_EQ(f.bias_rps().x, learnt_rps.x);
  EXPECT_EQ(f.bias_rps().y, learnt_rps.y);
  EXPECT_EQ(f.bias_rps().z, learnt_rps.z);
  // The attitude restarts from the next sample, here a tilted one.
  const Quat tilted = Quat::from_axis_angle({1, 0, 0}, 45.0f * kRadPerDeg);
  feed(f, still_sample(0, tilted, kGyroBias_rps));
  EXPECT_LT(attitude_error(f.quaternion(), tilted).total_deg, 0.01);

  f.reset(false);
  EXPECT_EQ(f.bias_rps().norm(), 0.0f);
}

TEST(AttitudeFilter, WithoutGyroTheInclinationFollowsTheLowPassedAccelerometer) {
  constexpr double kFlat_s = 5.0, kTilted_s = 20.0;
  constexpr float kTilt_deg = 30.0f;
  constexpr double kTolerance_deg = 0.5;
  const Quat flat = Quat::identity();
  const Quat tilted = Quat::from_axis_angle({1, 0, 0}, kTilt_deg * kRadPerDeg);
  AttitudeFilter f = make_filter();
  const auto feed_accel_only = [&f](const ImuSample& s) {
    f.update_without_gyro(s.accel_mps2, &s.mag_ut, kDt_s);
  };
  int64_t t_us = 0;
  for (; t_us < to_us(kFlat_s); t_us += kPeriod_us) feed_accel_only(still_sample(t_us, flat));
  EXPECT_LT(attitude_error(f.quaternion(), flat).total_deg, kTolerance_deg);

  // One sample after the step the estimate has moved only a little toward the
  // new tilt: the accelerometer is low-passed, not taken at face value.
  feed_accel_only(still_sample(t_us, tilted));
  const double first_tilt_deg = attitude_error(f.quaternion_6d(), flat).inclination_deg;
  EXPECT_GT(first_tilt_deg, 0.0);
  EXPECT_LT(first_tilt_deg, 0.1 * kTilt_deg);
  // A few time constants later it is there.
  const int64_t t_end_us = t_us + to_us(kTilted_s);
  for (t_us += kPeriod_us; t_us < t_end_us; t_us += kPeriod_us) feed_accel_only(still_sample(t_us, tilted));
  EXPECT_LT(attitude_error(f.quaternion_6d(), tilted).inclination_deg, kTolerance_deg);
  EXPECT_LT(attitude_error(f.quaternion(), tilted).total_deg, kTolerance_deg);
  // Nothing observes the bias without a gyroscope.
  EXPECT_EQ(f.bias_rps().norm(), 0.0f);
}

}  // namespace
}  // namespace kinema
