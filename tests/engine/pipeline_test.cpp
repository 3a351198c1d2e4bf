// Tests of engine/pipeline: sample checks and their ERROR events, gaps and
// the attitude restart, rest and motion, barometric altitude, the event queue
// and callback delivery, detectors, rate learning and event time order.
#include "engine/pipeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "engine/altitude.hpp"
#include "tests/engine/test_samples.hpp"

namespace kinema {
namespace {

using test::still_sample;
using test::to_us;

constexpr float kRate_hz = 100.0f;
constexpr int64_t kPeriod_us = static_cast<int64_t>(1e6f / kRate_hz);
constexpr int64_t kBaroPeriod_us = 40000;  // 25 Hz
constexpr float kSeaLevelish_hpa = 1000.0f;

PipelineSettings fixed_rate() {
  PipelineSettings s;
  s.imu_rate_hz = kRate_hz;
  return s;
}

std::vector<Event> drain(Pipeline& p) {
  std::vector<Event> out;
  Event buf[Pipeline::kQueueCapacity];
  size_t n;
  while ((n = p.poll(buf, Pipeline::kQueueCapacity)) > 0) out.insert(out.end(), buf, buf + n);
  return out;
}

std::vector<Event> of_class(const std::vector<Event>& events, EventClass cls) {
  std::vector<Event> out;
  for (const Event& e : events)
    if (e.cls == cls) out.push_back(e);
  return out;
}

/// Pushes still, level samples every `period_us` in [t0_us, t_end_us); returns the next time.
int64_t push_still(Pipeline& p, int64_t t0_us, int64_t t_end_us, const Quat& q = Quat::identity(),
                   int64_t period_us = kPeriod_us) {
  int64_t t_us = t0_us;
  for (; t_us < t_end_us; t_us += period_us) EXPECT_TRUE(p.push_imu(still_sample(t_us, q)));
  return t_us;
}

TEST(Pipeline, ImuHoleIsAGapFromThePreviousSampleToTheNext) {
  constexpr int64_t kHole_us = 8 * kPeriod_us;  // > gap_periods (5) nominal periods
  Pipeline p(fixed_rate());
  const int64_t t_next = push_still(p, 0, to_us(1.0));
  const int64_t t_before_us = t_next - kPeriod_us;
  const int64_t t_after_us = t_before_us + kHole_us;
  ASSERT_TRUE(p.push_imu(still_sample(t_after_us, Quat::identity())));
  const std::vector<Event> gaps = of_class(drain(p), EventClass::kGap);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].gap.sensor, SensorId::kImu);
  EXPECT_EQ(gaps[0].gap.duration_us, kHole_us);
  EXPECT_EQ(gaps[0].t_us, t_before_us);
  EXPECT_EQ(gaps[0].t_emit_us, t_after_us);
  EXPECT_EQ(p.stats().gaps, 1u);
}

// pipeline_fuzz: a clock that jumps to either end of int64. Stamps beyond
// +-kMaxTimeStampUs are refused (else detectors' stamp arithmetic
// overflows, and the interval from INT64_MIN + 1 to INT64_MAX too); a jump
// across the whole accepted range is more than the 56 bits of a GAP's
// duration, which saturates, and the GAP starts at the sample before.
TEST(Pipeline, StampsBeyondTheTimeRangeAreRefused) {
  Pipeline p(fixed_rate());
  for (const int64_t t_us : {INT64_MAX, INT64_MIN, kMaxTimeStampUs + 1, -kMaxTimeStampUs - 1}) {
    SCOPED_TRACE(t_us);
    EXPECT_FALSE(p.push_imu(still_sample(t_us, Quat::identity())));
    EXPECT_FALSE(p.push_baro(BaroSample{t_us, kSeaLevelish_hpa}));
    const std::vector<Event> errors = of_class(drain(p), EventClass::kError);
    ASSERT_EQ(errors.size(), 2u);
    EXPECT_EQ(errors[0].error.code, ErrorCode::kOutOfRange);
    EXPECT_EQ(errors[1].error.code, ErrorCode::kOutOfRange);
  }
  EXPECT_EQ(p.stats().rejected, 8u);
  EXPECT_TRUE(p.push_imu(still_sample(-kMaxTimeStampUs, Quat::identity())));
  EXPECT_TRUE(p.push_baro(BaroSample{-kMaxTimeStampUs, kSeaLevelish_hpa}));
}

// pipeline_fuzz: a queue that overflows on refused samples alone (every stamp
// out of range, never drained) reports the overflow (first, as always) at
// the newest refusal's time, "now"; it came at the last accepted time, 0
// before any, after every stamp pushed.
TEST(Pipeline, AQueueOverflowOnRefusalsAloneIsReportedAtTheNewest) {
  Pipeline p(fixed_rate());
  const int64_t t0_us = -kMaxTimeStampUs - to_us(100.0);
  const int refused = static_cast<int>(Pipeline::kQueueCapacity) + 5;
  int64_t t_us = t0_us;
  for (int i = 0; i < refused; ++i, t_us += kPeriod_us) {
    EXPECT_FALSE(p.push_imu(still_sample(t_us, Quat::identity())));
  }
  const int64_t newest_us = t_us - kPeriod_us;
  const std::vector<Event> errors = of_class(drain(p), EventClass::kError);
  ASSERT_FALSE(errors.empty());
  const Event& overflow = errors.front();
  EXPECT_EQ(overflow.error.code, ErrorCode::kQueueOverflow);
  EXPECT_EQ(overflow.t_emit_us, newest_us);
  EXPECT_EQ(overflow.t_us, newest_us);
  for (const Event& e : errors) EXPECT_LE(e.t_emit_us, overflow.t_emit_us);
}

// pipeline_fuzz: a time base below zero. The latest accepted time started at
// 0 and only rose, so a refused sample's ERROR was emitted at 0, in the
// stream's future, and finish() closed the detectors' episodes at 0.
TEST(Pipeline, NegativeTimeBaseKeepsTheLatestAcceptedTime) {
  Pipeline p(fixed_rate());
  const int64_t t_next = push_still(p, -to_us(10.0), -to_us(9.0));
  const int64_t t_last_us = t_next - kPeriod_us;
  EXPECT_EQ(p.last_t_us(), t_last_us);
  ImuSample bad = still_sample(t_next, Quat::identity());
  bad.accel_mps2.x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(p.push_imu(bad));
  EXPECT_FALSE(p.push_imu(still_sample(t_last_us - kPeriod_us, Quat::identity())));
  const std::vector<Event> errors = of_class(drain(p), EventClass::kError);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].t_emit_us, t_next);     // its own time: after the latest
  EXPECT_EQ(errors[1].t_emit_us, t_last_us);  // the latest accepted: not 0
}

TEST(Pipeline, ClockJumpAcrossTheTimeRangeIsAGapOfTheLongestDuration) {
  for (const int64_t t0_us : {int64_t{2231550}, -kMaxTimeStampUs, int64_t{-1}}) {
    SCOPED_TRACE(t0_us);
    Pipeline p(fixed_rate());
    const int64_t t_next = push_still(p, t0_us, t0_us + to_us(1.0));
    const int64_t t_before_us = t_next - kPeriod_us;
    ASSERT_TRUE(p.push_imu(still_sample(kMaxTimeStampUs, Quat::identity())));
    const std::vector<Event> gaps = of_class(drain(p), EventClass::kGap);
    ASSERT_EQ(gaps.size(), 1u);
    EXPECT_EQ(gaps[0].gap.duration_us, kMaxGapDurationUs);
    EXPECT_EQ(gaps[0].t_us, t_before_us);
    EXPECT_EQ(gaps[0].t_emit_us, kMaxTimeStampUs);
    // Barometer likewise.
    ASSERT_TRUE(p.push_baro(BaroSample{t0_us, kSeaLevelish_hpa}));
    ASSERT_TRUE(p.push_baro(BaroSample{kMaxTimeStampUs, kSeaLevelish_hpa}));
    const std::vector<Event> baro_gaps = of_class(drain(p), EventClass::kGap);
    ASSERT_EQ(baro_gaps.size(), 1u);
    EXPECT_EQ(baro_gaps[0].gap.duration_us, kMaxGapDurationUs);
    EXPECT_EQ(baro_gaps[0].t_us, t0_us);
  }
}

TEST(Pipeline, IntervalOfFivePeriodsIsNoGap) {
  Pipeline p(fixed_rate());
  const int64_t t_next = push_still(p, 0, to_us(1.0));
  ASSERT_TRUE(p.push_imu(still_sample(t_next - kPeriod_us + 5 * kPeriod_us, Quat::identity())));
  EXPECT_TRUE(of_class(drain(p), EventClass::kGap).empty());
}

TEST(Pipeline, LongHoleRestartsTheAttitudeFromTheNextSample) {
  constexpr float kTilt_deg = 40.0f;
  constexpr double kTolerance_deg = 0.05;
  const Quat tilted = Quat::from_axis_angle({1, 0, 0}, kTilt_deg * kRadPerDeg);
  const auto error_after_hole = [&](int64_t hole_us) {
    Pipeline p(fixed_rate());
    const int64_t t_next = push_still(p, 0, to_us(5.0));
    p.push_imu(still_sample(t_next - kPeriod_us + hole_us, tilted));
    return test::attitude_error(p.attitude(), tilted).inclination_deg;
  };
  // At least attitude_reset_gap_us: the new accelerometer reading is the attitude.
  EXPECT_LT(error_after_hole(PipelineSettings{}.attitude_reset_gap_us), kTolerance_deg);
  // A short gap keeps the attitude, which then follows through the low-pass.
  EXPECT_GT(error_after_hole(to_us(0.5)), 0.5 * kTilt_deg);
}

TEST(Pipeline, RepeatedOrBackwardsTimeIsRefused) {
  Pipeline p(fixed_rate());
  const int64_t t_next = push_still(p, 0, to_us(0.5));
  const int64_t t_last = t_next - kPeriod_us;
  const uint64_t accepted = p.stats().imu_samples;
  EXPECT_FALSE(p.push_imu(still_sample(t_last, Quat::identity())));
  EXPECT_FALSE(p.push_imu(still_sample(t_last - 3 * kPeriod_us, Quat::identity())));
  EXPECT_EQ(p.stats().rejected, 2u);
  EXPECT_EQ(p.stats().imu_samples, accepted);
  EXPECT_EQ(p.last_t_us(), t_last);
  push_still(p, t_next, t_next + to_us(0.1));

  const std::vector<Event> events = drain(p);
  const std::vector<Event> errors = of_class(events, EventClass::kError);
  ASSERT_EQ(errors.size(), 2u);
  for (const Event& e : errors) {
    EXPECT_EQ(e.error.code, ErrorCode::kTimeBackwards);
    EXPECT_EQ(e.error.sensor, SensorId::kImu);
    EXPECT_EQ(e.t_emit_us, t_last);  // "now", not the sample's own past time
  }
  EXPECT_EQ(errors[1].t_us, t_last - 3 * kPeriod_us);
  for (size_t i = 1; i < events.size(); ++i) EXPECT_GE(events[i].t_emit_us, events[i - 1].t_emit_us);
}

TEST(Pipeline, NonFiniteAndImplausibleImuSamplesAreRefused) {
  constexpr float kAbsurdGyro_rps = 100.0f;  // > max_gyro_rps (70, i.e. 4000 deg/s)
  Pipeline p(fixed_rate());
  const int64_t t_next = push_still(p, 0, to_us(0.5));
  ImuSample nan_accel = still_sample(t_next, Quat::identity());
  nan_accel.accel_mps2.y = std::numeric_limits<float>::quiet_NaN();
  ImuSample fast_gyro = still_sample(t_next, Quat::identity());
  fast_gyro.gyro_rps = {0.0f, kAbsurdGyro_rps, 0.0f};
  EXPECT_FALSE(p.push_imu(nan_accel));
  EXPECT_FALSE(p.push_imu(fast_gyro));
  EXPECT_EQ(p.stats().rejected, 2u);
  // The refused samples left no trace: the same time stamp is still free.
  EXPECT_TRUE(p.push_imu(still_sample(t_next, Quat::identity())));

  const std::vector<Event> errors = of_class(drain(p), EventClass::kError);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].error.code, ErrorCode::kNonFinite);
  EXPECT_EQ(errors[1].error.code, ErrorCode::kOutOfRange);
  EXPECT_EQ(errors[0].t_us, t_next);
}

TEST(Pipeline, RestAfterStillPeriodThenMotion) {
  constexpr double kStill_s = 5.0;
  constexpr float kTurnRate_dps = 60.0f;
  const float rest_min_time_s = PipelineSettings{}.attitude.rest_min_time_s;
  Pipeline p(fixed_rate());
  const int64_t t_move_us = push_still(p, 0, to_us(kStill_s));
  test::RigidBodyReading turning;
  turning.rate_rps = {0.0f, 0.0f, kTurnRate_dps * kRadPerDeg};
  p.push_imu(test::imu_sample(t_move_us, turning));

  const std::vector<Event> events = drain(p);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].cls, EventClass::kRest);
  // Still from the first sample on: REST is dated at the start of the still
  // period and emitted rest_min_time_s later.
  EXPECT_LE(std::llabs(events[0].t_us - 0), kPeriod_us);
  EXPECT_LE(std::llabs(events[0].t_emit_us - to_us(rest_min_time_s)), kPeriod_us);
  EXPECT_EQ(events[1].cls, EventClass::kMotion);
  EXPECT_EQ(events[1].t_us, t_move_us);
  EXPECT_EQ(events[1].t_emit_us, t_move_us);
  EXPECT_FALSE(p.at_rest());
}

/// What the frame reads while exact sensors, sampled at rate_hz, ride a
/// device that only rotates, about device x (horizontal: east at the start),
/// through angle_rad(t) at rate_rps(t). Judged after settle_s.
struct PureRotation {
  double worst_linear_mps2 = 0.0;  ///< largest |linear acceleration|, world frame
  double worst_gravity_mps2 = 0.0; ///< largest |frame gravity - accelerometer|
  double rms_linear_mps2 = 0.0;
  double worst_lead_deg = 0.0;     ///< reported attitude against the truth lead_periods later
};
template <class Angle, class Rate>
PureRotation rotate_about_x(float rate_hz, double duration_s, double settle_s, Angle angle_rad, Rate rate_rps) {
  PipelineSettings settings;
  settings.imu_rate_hz = rate_hz;
  Pipeline p(settings);
  const double period_s = 1.0 / rate_hz;
  const double lead_s = settings.attitude.latency_compensation_periods * period_s;
  const Vec3 east{1.0f, 0.0f, 0.0f};
  PureRotation out;
  test::Rms rms;
  for (int k = 0; k * period_s <= duration_s; ++k) {
    const double t_s = k * period_s;
    test::RigidBodyReading r;
    r.q = Quat::from_axis_angle(east, static_cast<float>(angle_rad(t_s)));
    r.rate_rps = east * static_cast<float>(rate_rps(t_s));
    const ImuSample s = test::imu_sample(to_us(t_s), r);
    EXPECT_TRUE(p.push_imu(s));
    if (t_s < settle_s) continue;
    const ImuFrame& f = p.last_frame();
    out.worst_linear_mps2 = std::fmax(out.worst_linear_mps2, f.linear_accel_world_mps2.norm());
    out.worst_gravity_mps2 = std::fmax(out.worst_gravity_mps2, (f.gravity_device_mps2 - s.accel_mps2).norm());
    rms.add(f.linear_accel_world_mps2.norm());
    const Quat ahead = Quat::from_axis_angle(east, static_cast<float>(angle_rad(t_s + lead_s)));
    out.worst_lead_deg = std::fmax(out.worst_lead_deg, test::attitude_error(f.attitude, ahead).total_deg);
  }
  out.rms_linear_mps2 = rms.value();
  return out;
}

std::string rate_name(const ::testing::TestParamInfo<float>& info) {
  return std::to_string(static_cast<int>(info.param * 10.0f)) + "dHz";
}

class PureRotationAt : public ::testing::TestWithParam<float> {};

TEST_P(PureRotationAt, SteadyTurnReadsNoLinearAcceleration) {
  const float rate_hz = GetParam();
  constexpr double kTurnRate_rps = 1.0;
  const PureRotation r = rotate_about_x(
      rate_hz, 8.0, 2.0, [](double t_s) { return kTurnRate_rps * t_s; }, [](double) { return kTurnRate_rps; });
  // Gravity taken out in the reported attitude, carried half a period ahead,
  // would leave g |w| dt / 2 (0.39 m/s^2 at 12.5 Hz, 0.025 at 200); float
  // rounding leaves ~1e-5.
  const double dt_s = 1.0 / rate_hz;
  const double lead_periods = PipelineSettings{}.attitude.latency_compensation_periods;
  const double leak_mps2 = kStandardGravity_mps2 * kTurnRate_rps * dt_s * lead_periods;
  EXPECT_LT(r.worst_linear_mps2, 0.1 * leak_mps2) << "leak " << leak_mps2;
  EXPECT_LT(r.worst_gravity_mps2, 0.1 * leak_mps2);
  // The reported attitude keeps that carry: it is the truth lead_periods
  // later (the carry itself is 2.3 deg at 12.5 Hz).
  const double lead_deg = lead_periods * kTurnRate_rps * dt_s * test::kDegPerRadD;
  EXPECT_LT(r.worst_lead_deg, 0.1 * lead_deg);
}

TEST_P(PureRotationAt, DeviceRockedToAndFroReadsNoLinearAcceleration) {
  const float rate_hz = GetParam();
  // Rocked about its own centre at 1 Hz, 3 rad/s at the peak (+-27 deg), as a
  // hand or a limb turns a device; judged once the rate's low-pass has settled.
  constexpr double kRock_hz = 1.0, kPeakRate_rps = 3.0;
  const double omega = 2.0 * 3.14159265358979323846 * kRock_hz;
  const PureRotation r = rotate_about_x(
      rate_hz, 16.0, 8.0, [&](double t_s) { return kPeakRate_rps / omega * std::sin(omega * t_s); },
      [&](double t_s) { return kPeakRate_rps * std::cos(omega * t_s); });
  // Integrating each rate over the interval before it puts the attitude half
  // an interval ahead of a changing rate: uncorrected, its gravity leaves
  // rms g |w| dt / 2 (0.83 m/s^2 at 12.5 Hz, 0.052 at 200). Carried back,
  // what remains is second order in the rocking's phase step per sample:
  // 8 % of that at 12.5 Hz, 2 % at 50, 0.5 % at 200.
  const double dt_s = 1.0 / rate_hz;
  const double leak_rms_mps2 = kStandardGravity_mps2 * kPeakRate_rps / std::sqrt(2.0) * dt_s * 0.5;
  EXPECT_LT(r.rms_linear_mps2, 0.1 * leak_rms_mps2) << "leak " << leak_rms_mps2;
}

INSTANTIATE_TEST_SUITE_P(Rates, PureRotationAt, ::testing::Values(12.5f, 50.0f, 200.0f), rate_name);

TEST(Pipeline, AltitudeFollowsThePressure) {
  constexpr float kPressures_hpa[] = {kSeaLevelish_hpa, 999.5f, 998.8f, 1001.2f};
  Pipeline p(fixed_rate());
  EXPECT_FALSE(p.has_altitude());
  int64_t t_us = 0;
  for (const float pressure_hpa : kPressures_hpa) {
    ASSERT_TRUE(p.push_baro({t_us, pressure_hpa}));
    EXPECT_TRUE(p.has_altitude());
    EXPECT_FLOAT_EQ(p.altitude_m(), pressure_altitude_m(pressure_hpa));
    EXPECT_EQ(p.last_pressure_hpa(), pressure_hpa);
    t_us += kBaroPeriod_us;
  }
  EXPECT_EQ(p.stats().baro_samples, std::size(kPressures_hpa));
}

TEST(Pipeline, AltitudeUsesTheReferencePressure) {
  PipelineSettings s = fixed_rate();
  s.altitude.reference_pressure_hpa = kSeaLevelish_hpa;
  Pipeline p(s);
  ASSERT_TRUE(p.push_baro({0, kSeaLevelish_hpa}));
  EXPECT_NEAR(p.altitude_m(), 0.0f, 1e-3f);
}

// review9: a reference that is no pressure gave every barometer reading a
// NaN altitude, handed to the detectors as a measurement.
TEST(Pipeline, AReferenceThatIsNoPressureIsTheStandardOne) {
  for (const float reference_hpa : {0.0f, -1013.25f, std::numeric_limits<float>::quiet_NaN(),
                                    std::numeric_limits<float>::infinity()}) {
    PipelineSettings s = fixed_rate();
    s.altitude.reference_pressure_hpa = reference_hpa;
    Pipeline p(s);
    EXPECT_EQ(p.settings().altitude.reference_pressure_hpa, kStandardSeaLevelPressure_hpa) << reference_hpa;
    ASSERT_TRUE(p.push_baro({0, kSeaLevelish_hpa}));
    EXPECT_FLOAT_EQ(p.altitude_m(), pressure_altitude_m(kSeaLevelish_hpa)) << reference_hpa;
  }
}

TEST(Pipeline, BarometerHoleIsAGap) {
  constexpr int64_t kBaroPeriod1Hz_us = 1000000;  // baro_nominal_period_us default
  constexpr int64_t kHole_us = 6 * kBaroPeriod1Hz_us;
  Pipeline p(fixed_rate());
  int64_t t_us = 0;
  for (int i = 0; i < 5; ++i, t_us += kBaroPeriod1Hz_us) ASSERT_TRUE(p.push_baro({t_us, kSeaLevelish_hpa}));
  const int64_t t_before_us = t_us - kBaroPeriod1Hz_us;
  ASSERT_TRUE(p.push_baro({t_before_us + kHole_us, kSeaLevelish_hpa}));
  const std::vector<Event> gaps = of_class(drain(p), EventClass::kGap);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].gap.sensor, SensorId::kBaro);
  EXPECT_EQ(gaps[0].gap.duration_us, kHole_us);
  EXPECT_EQ(gaps[0].t_us, t_before_us);
}

TEST(Pipeline, ImpossiblePressuresAreRefused) {
  Pipeline p(fixed_rate());
  ASSERT_TRUE(p.push_baro({0, kSeaLevelish_hpa}));
  const float altitude_m = p.altitude_m();
  EXPECT_FALSE(p.push_baro({kBaroPeriod_us, 0.0f}));
  EXPECT_FALSE(p.push_baro({kBaroPeriod_us, -5.0f}));
  EXPECT_FALSE(p.push_baro({kBaroPeriod_us, std::numeric_limits<float>::quiet_NaN()}));
  EXPECT_FALSE(p.push_baro({kBaroPeriod_us, std::numeric_limits<float>::infinity()}));
  EXPECT_EQ(p.altitude_m(), altitude_m);
  EXPECT_EQ(p.stats().rejected, 4u);
  const std::vector<Event> errors = of_class(drain(p), EventClass::kError);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0].error.code, ErrorCode::kOutOfRange);
  EXPECT_EQ(errors[1].error.code, ErrorCode::kOutOfRange);
  EXPECT_EQ(errors[2].error.code, ErrorCode::kNonFinite);
  EXPECT_EQ(errors[3].error.code, ErrorCode::kNonFinite);
  for (const Event& e : errors) EXPECT_EQ(e.error.sensor, SensorId::kBaro);
}

TEST(Pipeline, QueueOverflowIsReportedFirst) {
  constexpr size_t kExtra = 6;
  constexpr size_t kPushed = Pipeline::kQueueCapacity + kExtra;
  Pipeline p(fixed_rate());
  ImuSample bad = still_sample(0, Quat::identity());
  bad.accel_mps2.x = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i < kPushed; ++i) p.push_imu(bad);  // one ERROR each, never polled
  EXPECT_EQ(p.stats().events, kPushed);
  const std::vector<Event> events = drain(p);
  ASSERT_EQ(events.size(), Pipeline::kQueueCapacity + 1);
  EXPECT_EQ(events[0].cls, EventClass::kError);
  EXPECT_EQ(events[0].error.code, ErrorCode::kQueueOverflow);
  EXPECT_EQ(events[0].error.count, kExtra);
  for (size_t i = 1; i < events.size(); ++i) EXPECT_EQ(events[i].error.code, ErrorCode::kNonFinite);
  EXPECT_TRUE(drain(p).empty());
}

TEST(Pipeline, CallbackDeliversAtOnceAndQueuesNothing) {
  struct Received { std::vector<Event> events; };
  Received received;
  Pipeline p(fixed_rate());
  p.set_callback([](const Event& e, void* ctx) { static_cast<Received*>(ctx)->events.push_back(e); },
                 &received);
  ImuSample bad = still_sample(0, Quat::identity());
  bad.gyro_rps.z = std::numeric_limits<float>::infinity();
  p.push_imu(bad);
  ASSERT_EQ(received.events.size(), 1u);
  EXPECT_EQ(received.events[0].error.code, ErrorCode::kNonFinite);
  push_still(p, 0, to_us(2.0));  // REST arrives through the callback too
  EXPECT_EQ(of_class(received.events, EventClass::kRest).size(), 1u);
  Event out[Pipeline::kQueueCapacity];
  EXPECT_EQ(p.poll(out, Pipeline::kQueueCapacity), 0u);
}

/// Counts what the pipeline hands it and emits a STEP every kStepEvery samples.
class CountingDetector final : public Detector {
 public:
  static constexpr int kStepEvery = 10;
  void on_imu(const ImuFrame& frame, EventSink& sink) override {
    ++imu_calls;
    last_t_us = frame.sample->t_us;
    if (imu_calls % kStepEvery == 0) {
      Event e;
      e.cls = EventClass::kStep;
      e.t_us = e.t_emit_us = frame.sample->t_us;
      sink.emit(e);
    }
  }
  void on_gap(int64_t t_us) override { gap_times_us.push_back(t_us); }
  void reset() override { ++resets; }

  int imu_calls = 0, resets = 0;
  int64_t last_t_us = -1;
  std::vector<int64_t> gap_times_us;
};

TEST(Pipeline, DetectorSeesEveryAcceptedSampleAndEveryGap) {
  constexpr int kSamples = 100;
  constexpr int64_t kHole_us = 10 * kPeriod_us;
  CountingDetector d;
  Pipeline p(fixed_rate());
  ASSERT_TRUE(p.add_detector(&d));
  const int64_t t_next = push_still(p, 0, kSamples * kPeriod_us);
  ImuSample bad = still_sample(t_next, Quat::identity());
  bad.accel_mps2.z = std::numeric_limits<float>::quiet_NaN();
  p.push_imu(bad);                                     // refused: not seen
  p.push_imu(still_sample(0, Quat::identity()));       // refused: not seen
  const int64_t t_after_hole = t_next - kPeriod_us + kHole_us;
  p.push_imu(still_sample(t_after_hole, Quat::identity()));
  EXPECT_EQ(d.imu_calls, kSamples + 1);
  EXPECT_EQ(d.last_t_us, t_after_hole);
  ASSERT_EQ(d.gap_times_us.size(), 1u);
  EXPECT_EQ(d.gap_times_us[0], t_after_hole);
  EXPECT_EQ(of_class(drain(p), EventClass::kStep).size(),
            static_cast<size_t>((kSamples + 1) / CountingDetector::kStepEvery));
  p.reset();
  EXPECT_EQ(d.resets, 1);
}

TEST(Pipeline, DetectorSlotsAreBounded) {
  CountingDetector d[Pipeline::kMaxDetectors + 1];
  Pipeline p;
  for (size_t i = 0; i < Pipeline::kMaxDetectors; ++i) EXPECT_TRUE(p.add_detector(&d[i]));
  EXPECT_FALSE(p.add_detector(&d[Pipeline::kMaxDetectors]));
  EXPECT_FALSE(p.add_detector(nullptr));
}

/// Nominal times t_k = k T plus Gaussian jitter of `jitter_fraction` T,
/// clipped to 3 sigma (as the simulator does).
std::vector<int64_t> jittered_times_us(double period_s, int n, double jitter_fraction, uint64_t seed) {
  constexpr double kClipSigmas = 3.0;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, jitter_fraction);
  std::vector<int64_t> times(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double j = std::fmax(-kClipSigmas * jitter_fraction, std::fmin(kClipSigmas * jitter_fraction, normal(rng)));
    times[static_cast<size_t>(k)] = to_us((k + j) * period_s);
  }
  return times;
}

TEST(Pipeline, NominalRateIsLearntFromTheStream) {
  constexpr double kTrueRate_hz = 285.7;  // BROAD's rate, not the 100 Hz fallback
  constexpr double kJitter = 0.02;
  constexpr int kSamples = 2000;
  // The period is taken from the first interval and re-tuned when the running
  // mean drifts more than 10 % away, so it is right to within that.
  constexpr double kTolerance = 0.1;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    Pipeline p;  // imu_rate_hz = 0: measure it
    const std::vector<int64_t> times = jittered_times_us(1.0 / kTrueRate_hz, kSamples, kJitter, seed);
    for (const int64_t t_us : times) ASSERT_TRUE(p.push_imu(still_sample(t_us, Quat::identity())));
    EXPECT_NEAR(p.imu_period_s() * kTrueRate_hz, 1.0, kTolerance) << "seed " << seed;
    EXPECT_EQ(p.stats().gaps, 0u) << "seed " << seed;
  }
}

TEST(Pipeline, SlowStreamRateIsLearntWithoutGaps) {
  // Slower than fallback_rate_hz / gap_periods (20 Hz): the first interval
  // must teach the rate, not be taken for a hole.
  constexpr double kSlowRate_hz = 10.0;
  constexpr int kSamples = 50;
  constexpr double kTolerance = 0.01;
  Pipeline p;
  const int64_t period_us = to_us(1.0 / kSlowRate_hz);
  push_still(p, 0, kSamples * period_us, Quat::identity(), period_us);
  EXPECT_EQ(p.stats().gaps, 0u);
  EXPECT_NEAR(p.imu_period_s() * kSlowRate_hz, 1.0, kTolerance);
}

TEST(Pipeline, WrongNominalRateIsRelearntFromSteadyIntervals) {
  // Declared at 1000 Hz, delivered at 100 Hz: every interval is ten nominal
  // periods. The first rate_relearn_gaps - 1 of them are reported as gaps;
  // then the steady "gaps" are the rate, and the rest of the stream is not.
  PipelineSettings s;
  s.imu_rate_hz = 1000.0f;
  Pipeline p(s);
  constexpr int kSamples = 500;
  constexpr double kTolerance = 0.01;
  push_still(p, 0, kSamples * kPeriod_us);
  EXPECT_EQ(p.stats().gaps, static_cast<uint64_t>(s.rate_relearn_gaps - 1));
  EXPECT_NEAR(p.imu_period_s() * kRate_hz, 1.0, kTolerance);
}

// review9: an infinite nominal rate passed the "> 0 = given" test and set a
// nominal interval of 0 us, so that every interval of a steady stream was a
// gap until the rate was relearnt; any rate that is not a positive finite
// number now means "measure it", as 0 does.
TEST(Pipeline, ANominalRateThatIsNoRateIsMeasured) {
  for (const float rate_hz : {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(),
                              -100.0f}) {
    PipelineSettings s;
    s.imu_rate_hz = rate_hz;
    Pipeline p(s);
    EXPECT_EQ(p.settings().imu_rate_hz, 0.0f) << rate_hz;
    push_still(p, 0, 500 * kPeriod_us);
    EXPECT_EQ(p.stats().gaps, 0u) << rate_hz;
    EXPECT_NEAR(p.imu_period_s() * kRate_hz, 1.0, 0.01) << rate_hz;
  }
}

// review9: the rate assumed before the stream shows its own took any value;
// 0 or a negative one made the first period infinite or negative.
TEST(Pipeline, AFallbackRateThatIsNoRateIsTheDefault) {
  for (const float rate_hz : {0.0f, -100.0f, std::numeric_limits<float>::quiet_NaN(),
                              std::numeric_limits<float>::infinity()}) {
    PipelineSettings s;
    s.fallback_rate_hz = rate_hz;
    Pipeline p(s);
    EXPECT_EQ(p.settings().fallback_rate_hz, PipelineSettings{}.fallback_rate_hz) << rate_hz;
    EXPECT_NEAR(p.imu_period_s(), 1.0f / PipelineSettings{}.fallback_rate_hz, 1e-6f) << rate_hz;
    push_still(p, 0, 300 * kPeriod_us);
    const Quat q = p.attitude();
    EXPECT_TRUE(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) << rate_hz;
    EXPECT_EQ(p.stats().gaps, 0u) << rate_hz;
  }
}

TEST(Pipeline, RepeatedHolesBetweenRegularSamplesStayGaps) {
  // Holes of the same length, each followed by regular samples, are holes:
  // only gaps in a row teach a new rate.
  Pipeline p(fixed_rate());
  constexpr int kHoles = 6;
  constexpr int64_t kHole_us = 20 * kPeriod_us;
  constexpr int64_t kRun_us = 50 * kPeriod_us;
  int64_t t_us = 0;
  for (int h = 0; h < kHoles; ++h) t_us = push_still(p, t_us, t_us + kRun_us) + kHole_us - kPeriod_us;
  EXPECT_EQ(p.stats().gaps, static_cast<uint64_t>(kHoles - 1));
  EXPECT_NEAR(p.imu_period_s() * kRate_hz, 1.0, 0.01);
}

TEST(Pipeline, EmitTimesNeverGoBackwardsInAMixedStream) {
  constexpr double kRun_s = 20.0;
  constexpr double kJitter = 0.02;
  constexpr uint64_t kSeed = 7;
  constexpr double kMoveStart_s = 4.0, kMoveEnd_s = 8.0, kHoleStart_s = 12.0, kHoleEnd_s = 12.5;
  constexpr float kWobble_rps = 1.0f;
  constexpr double kWobble_hz = 2.0;
  Pipeline p;
  const int imu_n = static_cast<int>(kRun_s * kRate_hz);
  const int baro_n = static_cast<int>(kRun_s * 1e6 / kBaroPeriod_us);
  const std::vector<int64_t> imu_t = jittered_times_us(1.0 / kRate_hz, imu_n, kJitter, kSeed);
  const std::vector<int64_t> baro_t = jittered_times_us(kBaroPeriod_us / 1e6, baro_n, kJitter, kSeed + 1);
  std::vector<Event> events;
  size_t i = 0, b = 0;
  while (i < imu_t.size() || b < baro_t.size()) {
    const bool take_baro = b < baro_t.size() && (i == imu_t.size() || baro_t[b] < imu_t[i]);
    const int64_t t_us = take_baro ? baro_t[b] : imu_t[i];
    const double t_s = static_cast<double>(t_us) / test::kMicrosPerSecond;
    if (take_baro) {
      ++b;
      p.push_baro({t_us, kSeaLevelish_hpa - static_cast<float>(0.01 * t_s)});
      if (b % 50 == 0) p.push_baro({t_us, -1.0f});  // a refused reading now and then
    } else {
      ++i;
      if (t_s >= kHoleStart_s && t_s < kHoleEnd_s) continue;
      test::RigidBodyReading r;
      const bool moving = t_s >= kMoveStart_s && t_s < kMoveEnd_s;
      r.rate_rps = {moving ? kWobble_rps * static_cast<float>(std::sin(2.0 * kPi_rad * kWobble_hz * t_s)) : 0.0f,
                    0.0f, 0.0f};
      p.push_imu(test::imu_sample(t_us, r));
      if (i % 97 == 0) p.push_imu(test::imu_sample(t_us - kPeriod_us, r));  // out of order
    }
    const std::vector<Event> polled = drain(p);
    events.insert(events.end(), polled.begin(), polled.end());
  }
  // The stream exercised every kind of event the pipeline emits itself.
  EXPECT_FALSE(of_class(events, EventClass::kRest).empty());
  EXPECT_FALSE(of_class(events, EventClass::kMotion).empty());
  EXPECT_FALSE(of_class(events, EventClass::kGap).empty());
  EXPECT_FALSE(of_class(events, EventClass::kError).empty());
  for (size_t k = 1; k < events.size(); ++k)
    EXPECT_GE(events[k].t_emit_us, events[k - 1].t_emit_us) << "event " << k;
  for (const Event& e : events) EXPECT_LE(e.t_us, e.t_emit_us);
}

}  // namespace
}  // namespace kinema
