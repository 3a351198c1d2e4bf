// StepDetector on synthetic accelerometer streams built here (features tests
// link only features + engine): a gait-like signal (a sharp heel-strike pulse
// per step on top of the body's bounce) at several rates, and motions that
// are not walking.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "features/step_detector.hpp"

namespace kinema {
namespace {

constexpr float kG = 9.80665f;
constexpr float kPi = 3.14159265f;
constexpr float kMaxDelayS = 0.5f;  ///< the STEP event contract

struct Collect final : EventSink {
  std::vector<Event> events;
  void emit(const Event& e) override { events.push_back(e); }
};

/// Step pulse: a Gaussian bump of the acceleration magnitude at each heel
/// strike plus a sinusoidal bounce at the step rate, m/s^2.
struct Gait {
  float step_hz = 1.8f;
  float pulse_mps2 = 4.0f;
  float pulse_width_s = 0.08f;
  float bounce_mps2 = 1.5f;
  float t_first_s = 2.0f;   ///< first heel strike
  int steps = 60;
  /// Odd steps' heel strikes this much earlier, s: a device on one side of
  /// the body peaks unevenly within each stride.
  float uneven_s = 0.0f;
  /// This step's pulse is left out (-1: none): a step too weak for a lobe.
  int weak_step = -1;
  float strike_s(int k) const { return t_first_s + k / step_hz - ((k % 2) ? uneven_s : 0.0f); }
  float extra(float t) const {
    float a = 0.0f;
    const float period = 1.0f / step_hz;
    const float t_end = t_first_s + (steps - 1) * period;
    if (t > t_first_s - 0.5f * period && t < t_end + 0.5f * period) {
      a += bounce_mps2 * std::cos(2.0f * kPi * step_hz * (t - t_first_s));
    }
    for (int k = 0; k < steps; ++k) {
      if (k == weak_step) continue;
      const float u = (t - strike_s(k)) / pulse_width_s;
      if (std::fabs(u) < 6.0f) a += pulse_mps2 * std::exp(-0.5f * u * u);
    }
    return a;
  }
};

/// A frame carrying `s` at rate_hz; fused: with a gyroscope and an attitude.
ImuFrame frame_of(ImuSample& s, float rate_hz, bool fused) {
  s.has_gyro = fused;
  ImuFrame f;
  f.sample = &s;
  f.dt_s = 1.0f / rate_hz;
  f.fused = fused;
  return f;
}

/// Feeds an accelerometer-only stream (no gyroscope: frame.fused = false),
/// the device tilted and turned about its x axis by angle_rad(t), with the
/// extra acceleration along gravity.
template <typename F, typename A>
std::vector<Event> run_turning(StepDetector& det, float rate_hz, float duration_s, F extra_mps2, A angle_rad,
                               float noise = 0.05f) {
  Collect sink;
  std::mt19937 rng(7);
  std::normal_distribution<float> n(0.0f, noise);
  const float dt = 1.0f / rate_hz;
  const Vec3 up0 = Vec3{0.3f, 0.5f, 0.81f} * (1.0f / std::sqrt(0.09f + 0.25f + 0.6561f));
  ImuSample s;
  s.has_gyro = false;
  ImuFrame f;
  f.sample = &s;
  f.dt_s = dt;
  f.fused = false;
  for (int i = 0; static_cast<float>(i) * dt < duration_s; ++i) {
    const float t = static_cast<float>(i) * dt;
    s.t_us = static_cast<int64_t>(std::llround(static_cast<double>(i) * 1e6 / rate_hz));
    const float c = std::cos(angle_rad(t)), sn = std::sin(angle_rad(t));
    const Vec3 up{up0.x, c * up0.y - sn * up0.z, sn * up0.y + c * up0.z};
    const float a = kG + extra_mps2(t);
    s.accel_mps2 = up * a + Vec3{n(rng), n(rng), n(rng)};
    f.gravity_device_mps2 = up * kG;
    f.linear_accel_world_mps2 = Vec3{0.0f, 0.0f, a - kG};
    det.on_imu(f, sink);
  }
  return sink.events;
}

/// The same with the device held at one tilt.
template <typename F>
std::vector<Event> run(StepDetector& det, float rate_hz, float duration_s, F extra_mps2, float noise = 0.05f) {
  return run_turning(det, rate_hz, duration_s, extra_mps2, [](float) { return 0.0f; }, noise);
}

/// The gait at 100 Hz for duration_s, accelerometer only.
std::vector<Event> run_gait(StepDetector& det, const Gait& g, float duration_s) {
  return run(det, 100.0f, duration_s, [&](float t) { return g.extra(t); });
}

/// Feeds a fused stream (gyroscope present): the gait as world-vertical linear
/// acceleration, with the device's gravity direction turning about its x axis
/// at `tumble_hz` (0: held still) — a device turned over in the hand.
struct Swing {
  float hz = 0.0f;
  float horizontal_mps2 = 0.0f;  ///< amplitude along world x
  float rotation_rps = 0.0f;     ///< amplitude about device x
};
/// gyroless_sample >= 0: that sample comes without a gyroscope (has_gyro
/// false, not fused), its unused gyro_rps field NaN.
template <typename F>
uint32_t run_fused(float rate_hz, float duration_s, F vertical_mps2, float tumble_hz, Swing swing = {},
                   const StepDetectorSettings& settings = {}, int gyroless_sample = -1) {
  StepDetector det(settings);
  Collect sink;
  const float dt = 1.0f / rate_hz;
  ImuSample s;
  s.has_gyro = true;
  ImuFrame f;
  f.sample = &s;
  f.dt_s = dt;
  f.fused = true;
  for (int i = 0; static_cast<float>(i) * dt < duration_s; ++i) {
    const float t = static_cast<float>(i) * dt;
    s.t_us = static_cast<int64_t>(std::llround(static_cast<double>(i) * 1e6 / rate_hz));
    const float angle = 2.0f * kPi * tumble_hz * t;
    const Vec3 up{0.0f, std::sin(angle), std::cos(angle)};
    const float a = vertical_mps2(t);
    const float phase = 2.0f * kPi * swing.hz * t;
    const float h = swing.horizontal_mps2 * std::sin(phase);
    s.gyro_rps = Vec3{swing.rotation_rps * std::cos(phase), 0.0f, 0.0f};
    f.gravity_device_mps2 = up * kG;
    s.accel_mps2 = up * (kG + a) + Vec3{h, 0.0f, 0.0f};
    f.linear_accel_world_mps2 = Vec3{h, 0.0f, a};
    s.has_gyro = f.fused = i != gyroless_sample;
    if (!s.has_gyro) s.gyro_rps = Vec3{std::nanf(""), 0.0f, 0.0f};
    det.on_imu(f, sink);
  }
  return det.state().total;
}

/// The gait's pulses in |a|, accelerometer only, the device turned about its
/// x axis by angle_rad(t); returns the steps counted.
template <typename A>
uint32_t run_gait_turning(A angle_rad, const StepDetectorSettings& settings = {}) {
  Gait g;
  StepDetector det(settings);
  run_turning(det, 100.0f, 40.0f, [&](float t) { return g.extra(t); }, angle_rad);
  return det.state().total;
}

TEST(StepDetector, AccelOnlyDeviceTurnedOverInTheHandCountsNothing) {
  // Turned over at a steady rhythm (a full turn every 4 s) while the hand's
  // motion makes regular, gait-like pulses in |a|: a constant-rate turn does
  // not change |a|, so the step signal alone looks like a walk.
  const auto turned_over = [](float t) { return 2.0f * kPi * 0.25f * t; };
  EXPECT_EQ(run_gait_turning(turned_over), 0u);
  // The accelerometer's direction sweeping is what holds it back.
  StepDetectorSettings off;
  off.accel_max_tilt_spread_deg = 90.0f;
  EXPECT_NEAR(static_cast<int>(run_gait_turning(turned_over, off)), Gait{}.steps, 2);
}

TEST(StepDetector, AccelOnlyWalkSwingingAboutAFixedTiltStillCounts) {
  // A pocket on the thigh (+-25 deg) and a swinging arm (+-45 deg) swing once
  // per stride about a fixed tilt.
  const Gait g;
  for (const float amplitude_deg : {25.0f, 45.0f}) {
    SCOPED_TRACE(amplitude_deg);
    const auto swing = [&](float t) {
      return amplitude_deg * kPi / 180.0f * std::sin(2.0f * kPi * 0.5f * g.step_hz * t);
    };
    EXPECT_NEAR(static_cast<int>(run_gait_turning(swing)), g.steps, 2);
  }
}

TEST(StepDetector, FusedGaitCountsOnlyWhileTheTiltStaysBounded) {
  Gait g;
  const auto gait = [&](float t) { return g.extra(t); };
  EXPECT_NEAR(static_cast<int>(run_fused(100.0f, 40.0f, gait, 0.0f)), g.steps, 2);
  // The same bounce with the device tumbling (hand rotation, BROAD's
  // rotation trials) is not a walk.
  EXPECT_EQ(run_fused(100.0f, 40.0f, gait, 0.25f), 0u);
}

/// A fused gait whose device also swings horizontally at the stride
/// frequency by `swing_mps2` (amplitude) while rotating at up to
/// `rotation_rps` about its x axis (gravity direction held: the tilt check
/// passes): a limb's swing, or a hand moving the device.
uint32_t run_swinging(float swing_mps2, float rotation_rps) {
  Gait g;
  return run_fused(100.0f, 40.0f, [&](float t) { return g.extra(t); }, 0.0f,
                   Swing{0.5f * g.step_hz, swing_mps2, rotation_rps});
}

TEST(StepDetector, FusedLimbSwingStillCountsButHandMotionDoesNot) {
  const int steps = Gait{}.steps;
  // A thigh's swing: more horizontal than vertical energy, with the rotation
  // of a limb (3 rad/s): the body's bounce stands out against it (pocket).
  EXPECT_NEAR(static_cast<int>(run_swinging(5.0f, 3.0f)), steps, 2);
  // Without the swing the vertical dominates anyway.
  EXPECT_NEAR(static_cast<int>(run_swinging(0.0f, 0.0f)), steps, 2);
  // The same horizontal motion without rotation: a device translated by the
  // hand (BROAD's translation trials); no limb swings without turning.
  EXPECT_EQ(run_swinging(5.0f, 0.0f), 0u);
  // ... and with a fast rotation (6 rad/s, a device turned in the hand) the
  // bounce is too small for it.
  EXPECT_EQ(run_swinging(5.0f, 6.0f), 0u);
}

// review9 (pipeline_fuzz, the step signal forced to kVertical): a sample
// without a gyroscope in a 6-axis stream had its gyro_rps, which nobody
// sets, read into the rotation energy and the swing ring. A NaN there kept
// every later walk from being confirmed (the limb-swing gate compares with a
// NaN energy: 0 of 60 steps) and went into an int16 (undefined behaviour).
TEST(StepDetector, VerticalSignalReadsNoGyroscopeASampleDoesNotHave) {
  Gait g;
  StepDetectorSettings settings;
  settings.signal = StepSignal::kVertical;
  const auto walk = [&](int gyroless_sample) {
    return run_fused(100.0f, 40.0f, [&](float t) { return g.extra(t); }, 0.0f, Swing{0.5f * g.step_hz, 5.0f, 3.0f},
                     settings, gyroless_sample);
  };
  const uint32_t all_with_gyro = walk(-1);
  EXPECT_NEAR(static_cast<int>(all_with_gyro), g.steps, 2);
  // One accelerometer-only sample 1 s in, before the first step.
  EXPECT_NEAR(static_cast<int>(walk(100)), static_cast<int>(all_with_gyro), 1);
}

/// Two legs of a Timed-Up-and-Go walk, fused: 4 uneven steps (a pocket's
/// 0.36 / 0.76 s, so no early start, and too few for the full gate's 5), a
/// 1.5 s turn (180 deg about the vertical, no heel strike), 4 more steps;
/// sharp heel-strike pulses without the bounce between them.
/// The device rotates about its x axis (horizontal: gravity along z) at
/// rotation_hz with amplitude rotation_rps from lead_steps steps before the
/// first strike (default 1: the leg swings forward before its first strike)
/// to one step after the last, sampled at rate_hz. Returns the steps counted.
/// A rigid device on a limb (ArmSwing) also moves horizontally with its
/// tangential acceleration, and its gravity direction follows the rotation.
struct ArmSwing {
  float lever_m = 0.0f;        ///< distance from the swing's pivot (tangential acceleration = lever x d(rate)/dt)
  float hand_mps2 = 0.0f;      ///< horizontal translation amplitude at rotation_hz, not from the rotation
  bool tilt_follows = false;   ///< the gravity direction turns with the rotation (else held still)
};
uint32_t run_short_walk_with_turn(float rotation_hz, float rotation_rps, int steps_per_leg = 4,
                                  float lead_steps = 1.0f, const StepDetectorSettings& settings = {},
                                  const ArmSwing& arm = {}, float rate_hz = 100.0f) {
  Gait a, b;
  a.steps = b.steps = steps_per_leg;
  a.uneven_s = b.uneven_s = 0.2f;
  a.bounce_mps2 = b.bounce_mps2 = 0.0f;  // sharp heel strikes only, as a pocket sees them
  a.pulse_width_s = b.pulse_width_s = 0.04f;
  const float turn_start_s = a.strike_s(a.steps - 1), turn_s = 1.5f;
  b.t_first_s = turn_start_s + turn_s;
  const float step_s = 1.0f / a.step_hz;
  const float from_s = a.t_first_s - lead_steps * step_s, to_s = b.strike_s(b.steps - 1) + step_s;
  StepDetector det(settings);
  Collect sink;
  ImuSample s;
  ImuFrame f = frame_of(s, rate_hz, true);
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.05f);  // m/s^2, as run()
  for (int i = 0; static_cast<float>(i) < (to_s + 2.0f) * rate_hz; ++i) {
    const float t = static_cast<float>(i) / rate_hz;
    s.t_us = static_cast<int64_t>(std::llround(static_cast<double>(i) * 1e6 / rate_hz));
    const bool swinging = t >= from_s && t <= to_s;
    const float w = 2.0f * kPi * rotation_hz, phase = w * t;
    const float swing = swinging ? rotation_rps * std::cos(phase) : 0.0f;
    const float yaw = t > turn_start_s && t < b.t_first_s ? kPi / turn_s : 0.0f;
    s.gyro_rps = Vec3{swing, 0.0f, yaw};
    const float v = a.extra(t) + b.extra(t) + noise(rng);
    const float h = swinging ? (arm.lever_m * rotation_rps * w + arm.hand_mps2) * std::sin(phase) : 0.0f;
    const float tilt_rad = swinging && arm.tilt_follows ? rotation_rps / w * std::sin(phase) : 0.0f;
    const Vec3 g_dir{0.0f, std::sin(tilt_rad), std::cos(tilt_rad)};
    f.gravity_device_mps2 = g_dir * kG;
    s.accel_mps2 = g_dir * (kG + v);
    f.linear_accel_world_mps2 = Vec3{h, 0.0f, v};
    det.on_imu(f, sink);
  }
  return det.state().total;
}

TEST(StepDetector, FusedShortWalkWithATurnConfirmsOnTheLimbSwing) {
  const float step_hz = Gait{}.step_hz;
  // A thigh swinging once per stride (3 rad/s, half the step frequency):
  // each leg confirms on its third or fourth step (the swing start), the
  // walk after the turn resumes.
  const uint32_t swung = run_short_walk_with_turn(0.5f * step_hz, 3.0f);
  EXPECT_GE(swung, 6u);
  EXPECT_LE(swung, 8u);
  // Without the swing the same lobes are too few and too uneven for a walk.
  EXPECT_EQ(run_short_walk_with_turn(0.5f * step_hz, 0.0f), 0u);
}

TEST(StepDetector, FusedSwingStartAlsoCountsTheRunsEarlierSteps) {
  // Legs of 6 steps, the full gate set to 7 candidates so that it takes
  // neither, and the swing starting only at the first strike: the rotation
  // ring holds two strides of swing first at the fifth candidate. The swing
  // start then also counts the leg's first two steps, which keep the stride
  // (10 in all if it counted only its three); the leg after the turn resumes.
  StepDetectorSettings s;
  s.min_regular_steps = 6;
  EXPECT_EQ(run_short_walk_with_turn(0.5f * Gait{}.step_hz, 3.0f, 6, 0.0f, s), 12u);
}

TEST(StepDetector, FusedRotationAtTheLobeRateIsNoSwing) {
  // The same lobes with the device rocked in the hand once per lobe (a turn
  // of the wrist makes each lobe): the rotation repeats at one step instead
  // of reversing, so it is no limb's swing.
  const float step_hz = Gait{}.step_hz;
  EXPECT_EQ(run_short_walk_with_turn(step_hz, 3.0f), 0u);
  // Nor is a rotation at a rate of its own (1.3 times the stride's).
  EXPECT_EQ(run_short_walk_with_turn(0.65f * step_hz, 3.0f), 0u);
}

/// The short walk with the device swinging once per stride on `arm`.
uint32_t run_arm_walk(const ArmSwing& arm, float rotation_rps, int steps_per_leg = 4, float lead_steps = 1.0f,
                      const StepDetectorSettings& settings = {}, float rate_hz = 100.0f) {
  return run_short_walk_with_turn(0.5f * Gait{}.step_hz, rotation_rps, steps_per_leg, lead_steps, settings, arm,
                                  rate_hz);
}
/// A watch: on the forearm, 0.6 m from the shoulder, tilting with its swing.
constexpr ArmSwing kWrist{0.6f, 0.0f, true};

TEST(StepDetector, FusedWristWalkConfirmsOnTheArmsLever) {
  // The forearm swings once per stride (3 rad/s, +-30 deg), so the wrist's
  // tangential acceleration (10 m/s^2) swamps the heel strikes' vertical: the
  // vertical check fails, and the linear acceleration per rad/s (the lever)
  // opens the swing start.
  const uint32_t counted = run_arm_walk(kWrist, 3.0f);
  EXPECT_GE(counted, 6u);
  EXPECT_LE(counted, 8u);
  // Without the lever alternative the same walk never confirms.
  StepDetectorSettings off;
  off.swing_min_linear_per_rotation_mps = 0.0f;
  EXPECT_EQ(run_arm_walk(kWrist, 3.0f, 4, 1.0f, off), 0u);
}

TEST(StepDetector, FusedWristWalkSwingingWiderThanAPocketKeepsCounting) {
  // The forearm swung through +-46 deg (4.5 rad/s): a tilt spread past the
  // pocket's 30 deg bound, within the long lever's 35. Legs of 8 steps: the
  // walk opened on the lever keeps counting to each leg's end.
  const uint32_t counted = run_arm_walk(kWrist, 4.5f, 8);
  EXPECT_GE(counted, 14u);
  // Held to the pocket's bound instead, the walk ends as the swing's spread
  // passes it (6 counted).
  StepDetectorSettings narrow;
  narrow.swing_max_tilt_spread_deg = narrow.max_tilt_spread_deg;
  EXPECT_LT(run_arm_walk(kWrist, 4.5f, 8, 1.0f, narrow), counted / 2);
}

TEST(StepDetector, FusedHandMotionOnAShortLeverOrTumblingIsNoWristWalk) {
  // The same lobes and rotation, the device rocked in the hand about a point
  // 5 cm off while the hand moves it sideways (2 m/s^2): too little linear
  // acceleration per rad/s for a limb.
  EXPECT_EQ(run_arm_walk(ArmSwing{0.05f, 2.0f, true}, 3.0f), 0u);
  // A device swept on the arm's lever but turned through +-60 deg (6 rad/s,
  // from 2 s before the lobes): its tilt spread is past the swing's bound.
  EXPECT_EQ(run_arm_walk(kWrist, 6.0f, 4, 4.0f), 0u);
  // With the swing's tilt bound opened, that one would count: the tilt is
  // what holds it back.
  StepDetectorSettings wide;
  wide.swing_max_tilt_spread_deg = 89.0f;
  EXPECT_GT(run_arm_walk(kWrist, 6.0f, 4, 4.0f, wide), 0u);
}

TEST(StepDetector, FusedLeverBoundIsTheSameAtEveryRate) {
  // A device 0.25 m from its swing's pivot (0.25 m x W = 1.4 m/s per rad/s
  // before the low-pass), just past the 1.25 m/s bound, and 0.2 m, short of
  // it. The frame's linear acceleration holds no timing leak of the attitude
  // (the engine takes gravity out in the accelerometer's own attitude), so
  // the bound needs no allowance that grows with the sampling interval:
  // each counts alike at 25, 50 and 100 Hz (with steps16's + g dt / 2 on
  // the bound the first counted 0 at 25 Hz and 4 at 50 and 100).
  for (float rate_hz : {25.0f, 50.0f, 100.0f}) {
    SCOPED_TRACE(rate_hz);
    EXPECT_EQ(run_arm_walk(ArmSwing{0.25f, 0.0f, true}, 3.0f, 4, 1.0f, {}, rate_hz), 8u);
    EXPECT_EQ(run_arm_walk(ArmSwing{0.2f, 0.0f, true}, 3.0f, 4, 1.0f, {}, rate_hz), 0u);
  }
}

TEST(StepDetector, FusedHandTranslationIsNoLongerLeverThanAnArm) {
  // The same lobes with the device turned a little once per stride (1 rad/s)
  // while the hand sweeps it sideways (8 m/s^2): 8 m/s of linear
  // acceleration per rad/s, more than an arm's lever gives a wrist (BROAD's
  // fast translation, trial 16, opened a walk so at 50 and 500 Hz).
  const ArmSwing hand{0.0f, 8.0f, true};
  EXPECT_EQ(run_arm_walk(hand, 1.0f), 0u);
  // Without the cap the lever takes it for a wrist's walk.
  StepDetectorSettings uncapped;
  uncapped.swing_max_linear_per_rotation_mps = 0.0f;
  EXPECT_GT(run_arm_walk(hand, 1.0f, 4, 1.0f, uncapped), 0u);
}

TEST(StepDetector, CountsAGaitAtEveryRateWithinTheDelayContract) {
  for (float rate : {12.5f, 25.0f, 50.0f, 100.0f, 200.0f, 500.0f}) {
    StepDetector det;
    Gait g;
    const auto events = run(det, rate, 40.0f, [&](float t) { return g.extra(t); });
    SCOPED_TRACE(rate);
    // Measured: 60 of 60 at every rate. At 12.5 Hz (a heel-strike pulse one or
    // two samples wide) 56 until the steps13 round: the autocorrelation ring
    // took one entry per sample below its 20 Hz, so its lags were off in time.
    EXPECT_NEAR(static_cast<int>(det.state().total), g.steps, 1);
    ASSERT_FALSE(events.empty());
    uint32_t last = 0;
    for (const Event& e : events) {
      EXPECT_EQ(e.cls, EventClass::kStep);
      EXPECT_LE(e.t_emit_us - e.t_us, static_cast<int64_t>(kMaxDelayS * 1e6f));
      EXPECT_GE(e.t_emit_us, e.t_us);
      EXPECT_GT(e.step.count, last);
      last = e.step.count;
    }
    EXPECT_EQ(events.back().step.count, det.state().total);
    // Every emitted step lies near a true heel strike (filter delay removed).
    const float period = 1.0f / g.step_hz;
    for (const Event& e : events) {
      const float t = static_cast<float>(e.t_us) * 1e-6f;
      const float k = std::round((t - g.t_first_s) / period);
      EXPECT_LT(std::fabs(t - (g.t_first_s + k * period)), 0.1f) << t;
    }
    // Steps not emitted individually are the walk's first ones, counted at
    // confirmation; they and the events add up to the total.
    EXPECT_EQ(det.state().unemitted + events.size(), det.state().total);
    EXPECT_EQ(det.state().walks, 1u);
  }
}

/// The step signal after a device at rest (1 g on its z axis) reads one
/// sample of `spike_mps2` on z at rate_hz, accelerometer alone.
float signal_after_one_spike(float rate_hz, float spike_mps2, const StepDetectorSettings& settings = {}) {
  StepDetector det(settings);
  Collect sink;
  ImuSample s;
  const ImuFrame f = frame_of(s, rate_hz, false);
  for (int i = 0; i < static_cast<int>(3.0f * rate_hz); ++i) {
    s.t_us = static_cast<int64_t>(std::llround(static_cast<double>(i) * 1e6 / rate_hz));
    s.accel_mps2 = Vec3{0.0f, 0.0f, i == static_cast<int>(2.0f * rate_hz) ? spike_mps2 : kG};
    det.on_imu(f, sink);
    if (i == static_cast<int>(2.0f * rate_hz)) return det.signal_mps2();
  }
  return 0.0f;
}

TEST(StepDetector, AccelOnlyPointSamplesAreReadAtTheLowestFullScale) {
  // At 12.5 Hz a sample (0.08 s) spans more than a heel strike's impact
  // (~0.04 s): a 4 g sample weighs no more than a 2 g one, as a +-2 g device
  // reads both (Oxford back pockets as point samples: 87.7 -> 97.9 %).
  EXPECT_FLOAT_EQ(signal_after_one_spike(12.5f, 4.0f * kG), signal_after_one_spike(12.5f, 2.0f * kG));
  EXPECT_GT(signal_after_one_spike(12.5f, 2.0f * kG), signal_after_one_spike(12.5f, 1.5f * kG));
  // At 25 Hz and above the samples resolve the impact, read in full.
  for (float rate_hz : {25.0f, 100.0f}) {
    SCOPED_TRACE(rate_hz);
    EXPECT_GT(signal_after_one_spike(rate_hz, 4.0f * kG), signal_after_one_spike(rate_hz, 2.0f * kG));
  }
  // And with the bound off at 12.5 Hz too.
  StepDetectorSettings off;
  off.point_sample_full_scale_mps2 = 0.0f;
  EXPECT_GT(signal_after_one_spike(12.5f, 4.0f * kG, off), signal_after_one_spike(12.5f, 2.0f * kG, off));
}

TEST(StepDetector, CadenceAndDistanceFollowTheStrideModel) {
  StepDetectorSettings s;
  s.user_height_m = 1.80f;
  StepDetector det(s);
  Gait g;
  g.step_hz = 110.0f / 60.0f;  // the model's reference cadence
  run(det, 100.0f, 40.0f, [&](float t) { return g.extra(t); });
  const StepCounterState st = det.state();
  ASSERT_NEAR(static_cast<int>(st.total), g.steps, 2);
  // Cadence at the end is 0 (the walk ended); the distance is steps x 0.415 x h.
  EXPECT_FALSE(st.walking);
  EXPECT_NEAR(st.distance_m, static_cast<float>(st.total) * 0.415f * 1.80f, 0.02f * st.distance_m);
  // A taller user at the same count walks farther.
  StepDetector tall(s);
  tall.set_user_height_m(2.0f);
  run(tall, 100.0f, 40.0f, [&](float t) { return g.extra(t); });
  EXPECT_GT(tall.state().distance_m, st.distance_m * 1.05f);
}

// review9: the settings took any height, and one that is not positive or
// not finite made the distance run backwards or stop being a number
// (set_user_height_m refused such heights; the constructor did not).
TEST(StepDetector, AHeightThatIsNoPersonsIsTheDefault) {
  Gait g;
  StepDetector reference;
  run_gait(reference, g, 40.0f);
  ASSERT_GT(reference.state().distance_m, 0.0f);
  const float inf = std::numeric_limits<float>::infinity();
  for (const float height_m : {-1.7f, 0.0f, std::nanf(""), inf}) {
    StepDetectorSettings s;
    s.user_height_m = height_m;
    StepDetector det(s);
    EXPECT_EQ(det.settings().user_height_m, StepDetectorSettings{}.user_height_m) << height_m;
    run_gait(det, g, 40.0f);
    EXPECT_EQ(det.state().distance_m, reference.state().distance_m) << height_m;
    det.set_user_height_m(inf);
    EXPECT_EQ(det.settings().user_height_m, StepDetectorSettings{}.user_height_m);
  }
}

TEST(StepDetector, CadenceWhileWalking) {
  StepDetector det;
  Gait g;
  g.steps = 200;
  g.step_hz = 2.0f;
  run(det, 100.0f, 60.0f, [&](float t) { return g.extra(t); });
  EXPECT_TRUE(det.state().walking);
  EXPECT_NEAR(det.state().cadence_spm, 120.0f, 3.0f);
}

TEST(StepDetector, NothingWhenStillOrNoisy) {
  StepDetector det;
  auto events = run(det, 100.0f, 30.0f, [](float) { return 0.0f; }, 0.3f);
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(det.state().total, 0u);
}

TEST(StepDetector, NothingFromAFewBumps) {
  // Two steps are too few for a walk.
  {
    StepDetector det;
    Gait g;
    g.steps = 2;
    EXPECT_TRUE(run_gait(det, g, 10.0f).empty());
    EXPECT_EQ(det.state().total, 0u);
  }
  // Three knocks of unlike strength (a phone put down, picked up, tapped), at
  // walking-like intervals: not alike enough for an early start, too few for
  // the full gate.
  StepDetector det;
  const float at_s[] = {2.0f, 2.55f, 3.1f}, knock_mps2[] = {4.0f, 9.0f, 2.5f};
  const auto events = run(det, 100.0f, 10.0f, [&](float t) {
    float a = 0.0f;
    for (int k = 0; k < 3; ++k) {
      const float u = (t - at_s[k]) / 0.05f;
      if (std::fabs(u) < 6.0f) a += knock_mps2[k] * std::exp(-0.5f * u * u);
    }
    return a;
  });
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(det.state().total, 0u);
}

TEST(StepDetector, AlikeStepsStartAWalkOnTheThirdStep) {
  // Even, walking-sized steps confirm on two intervals: the first two steps
  // are counted (too old for events), the third has the first event.
  {
    StepDetector det;
    const Gait g;
    const auto events = run_gait(det, g, 40.0f);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.front().step.count, 3u);
    EXPECT_EQ(det.state().unemitted, 2u);
    EXPECT_EQ(det.state().walks, 1u);
    EXPECT_NEAR(static_cast<int>(det.state().total), g.steps, 2);
  }
  // Steps above 1 g peak to valley (a run, or a shake) wait for the full
  // gate's 4 regular intervals.
  {
    StepDetector det;
    Gait g;
    g.pulse_mps2 = 10.0f;
    g.bounce_mps2 = 3.0f;
    const auto events = run_gait(det, g, 40.0f);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.front().step.count, 5u);
    EXPECT_EQ(det.state().unemitted, 4u);
  }
  // So do uneven steps (a front pocket's 0.33 / 0.79 s).
  StepDetector det;
  Gait g;
  g.uneven_s = 0.23f;
  ASSERT_FALSE(run_gait(det, g, 40.0f).empty());
  EXPECT_EQ(det.state().unemitted, 4u);
}

TEST(StepDetector, UnevenStepsWithinRegularStridesAreOneWalk) {
  // Intervals alternating 0.33 / 0.79 s (strides 1.11 s), as a front pocket
  // shows them: every step counts and the walk never breaks.
  StepDetector det;
  Gait g;
  g.uneven_s = 0.23f;
  const auto events = run(det, 100.0f, 40.0f, [&](float t) { return g.extra(t); });
  EXPECT_NEAR(static_cast<int>(det.state().total), g.steps, 2);
  EXPECT_EQ(det.state().walks, 1u);
  for (const Event& e : events) EXPECT_LE(e.t_emit_us - e.t_us, static_cast<int64_t>(kMaxDelayS * 1e6f));
}

TEST(StepDetector, OneMissedStepIsCountedAndTheWalkGoesOn) {
  StepDetector det;
  Gait g;
  g.weak_step = 30;
  run(det, 100.0f, 40.0f, [&](float t) { return g.extra(t); });
  EXPECT_NEAR(static_cast<int>(det.state().total), g.steps, 2);
  EXPECT_EQ(det.state().walks, 1u);
}

TEST(StepDetector, AWalkResumesSoonAfterAPause) {
  // Two walks 1.5 s apart (a door): the second is taken up after 2 regular
  // intervals instead of 4, so fewer of its first steps go without an event.
  // Uneven steps (a front pocket), which the early start does not take.
  const float period = 1.0f / 1.8f;
  Gait a, b;
  a.steps = b.steps = 30;
  a.uneven_s = b.uneven_s = 0.15f;
  b.t_first_s = a.strike_s(a.steps - 1) + 1.5f;
  StepDetector det;
  const auto events = run(det, 100.0f, 50.0f, [&](float t) { return a.extra(t) + b.extra(t); });
  EXPECT_NEAR(static_cast<int>(det.state().total), 60, 2);
  EXPECT_EQ(det.state().walks, 2u);
  // The first walk leaves its first 4 steps without an event, the resumed
  // one 2.
  EXPECT_LE(det.state().unemitted, 6u + 1u) << "period " << period;
  // A pause longer than resume_window_s starts over.
  Gait c = b;
  c.t_first_s = a.strike_s(a.steps - 1) + 5.0f;
  StepDetector late;
  run(late, 100.0f, 50.0f, [&](float t) { return a.extra(t) + c.extra(t); });
  EXPECT_EQ(late.state().walks, 2u);
  EXPECT_GE(late.state().unemitted, 8u);
}

TEST(StepDetector, NothingFromASlowRegularHeave) {
  // A device moved up and down by hand, or buzzing on a table in bursts, at
  // 40 a minute (BROAD trials 14 and 27): regular, but slower than walking.
  StepDetector det;
  Gait g;
  g.step_hz = 40.0f / 60.0f;
  g.steps = 40;
  g.pulse_width_s = 0.25f;
  run(det, 100.0f, 70.0f, [&](float t) { return g.extra(t); });
  EXPECT_EQ(det.state().total, 0u);
}

TEST(StepDetector, AShortHoleInTheSamplesKeepsTheWalk) {
  // A phone delivering in bursts: every 2 s a 0.12 s hole (the engine calls
  // on_gap before the sample after it).
  Gait g;
  StepDetector det;
  Collect sink;
  const Vec3 up{0.0f, 0.0f, 1.0f};
  ImuSample s;
  ImuFrame f;
  f.sample = &s;
  f.fused = false;
  int64_t last_us = 0;
  for (int i = 0; i < 4000; ++i) {
    const int64_t t_us = static_cast<int64_t>(i) * 10000;
    if (i % 200 > 0 && i % 200 < 12) continue;
    if (last_us != 0 && t_us - last_us > 50000) det.on_gap(t_us);
    f.dt_s = last_us != 0 ? static_cast<float>(t_us - last_us) * 1e-6f : 0.01f;
    last_us = t_us;
    s.t_us = t_us;
    s.accel_mps2 = up * (kG + g.extra(static_cast<float>(t_us) * 1e-6f));
    det.on_imu(f, sink);
  }
  EXPECT_EQ(det.state().walks, 1u);
  EXPECT_NEAR(static_cast<int>(det.state().total), g.steps, 3);
}

/// Identical pulses of `height_mps2` and Gaussian width `width_s` at the given
/// times, along gravity.
std::vector<Event> run_pulses(StepDetector& det, const std::vector<float>& at_s, float height_mps2, float width_s,
                              float duration_s) {
  return run(det, 100.0f, duration_s, [&](float t) {
    float a = 0.0f;
    for (float c : at_s) {
      const float u = (t - c) / width_s;
      if (std::fabs(u) < 6.0f) a += height_mps2 * std::exp(-0.5f * u * u);
    }
    return a;
  });
}

TEST(StepDetector, AWalkWaitsForTheLateKnownCandidateOfAMissedStep) {
  // Steps with one left out: the candidate after the hole lands a stride
  // after the last step, and is known only when its lobe ends, ~0.2-0.3 s
  // after its time (more behind a low-rate device's own filter). The walk
  // waits for it, timed from when the last step was known: one walk, at an
  // ordinary and a slow cadence (0.55 s and 0.9 s steps; timed from the last
  // step's time, 1.6 intervals + 0.5 s, the slow walk broke in two).
  for (float interval_s : {0.55f, 0.9f}) for (float width_s : {0.04f, 0.08f, 0.12f}) {
    SCOPED_TRACE(testing::Message() << interval_s << " s, width " << width_s << " s");
    std::vector<float> at;
    for (int k = 0; k < 40; ++k) {
      if (k != 20) at.push_back(2.0f + interval_s * static_cast<float>(k));
    }
    StepDetector det;
    run_pulses(det, at, 4.0f, width_s, 3.0f + 40.0f * interval_s);
    EXPECT_EQ(det.state().walks, 1u);
    EXPECT_NEAR(static_cast<int>(det.state().total), 40, 1);
  }
}

/// Times from t0_s to t1_s with uniformly random gaps in [gap_lo_s, gap_hi_s].
std::vector<float> random_times(uint32_t seed, float gap_lo_s, float gap_hi_s, float t0_s, float t1_s) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> gap(gap_lo_s, gap_hi_s);
  std::vector<float> at;
  for (float t = t0_s; t < t1_s; t += gap(rng)) at.push_back(t);
  return at;
}

// Known gap (issue 10): random jolts at 0.3-1.5 s still count, 41 steps here
// in 4 walks (over seeds 1-20 of this stream 12-55, median 41.5): now and then
// two to four intervals fall regular by chance, start a walk, and the walking
// rule's stride tolerance takes more. Refusing either gate a run with an
// earlier candidate off its cadence (plus a stride autocorrelation of 0.6)
// brings this seed to 4 and the 20 seeds to median 21.5, but the spsw walks,
// which start right after standing up, drop from 47.1 / 37.6 to 27.6 / 26.9
// steps/min (docs/notes/steps.md, "What is still short"). Enabled when fixed.
TEST(StepDetector, DISABLED_NothingFromIrregularJolts) {
  // Random jolts of walking size at random intervals (a bumpy ride).
  StepDetector det;
  run_pulses(det, random_times(3, 0.3f, 1.5f, 1.0f, 60.0f), 4.0f, 0.05f, 60.0f);
  EXPECT_LE(det.state().total, 6u) << "irregular jolts counted as a walk";
}

// Known gap (issue 10): counts 90 steps. Random 2-4 Hz taps make strides (two
// candidate intervals) that vary by about 14 % rms, about as much as the
// Oxford walks' irregular stretches (same-foot interval spread 0.12 at their
// 95th percentile): once a walk is confirmed, a tap always lands near the next
// expected step. Ending walks on a running spread of 0.12-0.15 still counts
// 67-75 here and costs the Oxford F1 0.004-0.012 (docs/notes/steps.md, "What is still short").
// Enabled when fixed.
TEST(StepDetector, DISABLED_NothingFromIrregularTapping) {
  // A finger tapping the device at an irregular 2-4 Hz (gaps 0.25-0.5 s) for
  // 40 s: sharp taps (8 m/s^2, 20 ms) whose low-passed lobes are step-sized.
  // Taps closer than the shortest step interval merge, so the candidates fall
  // at 0.29-1 s, in the walking band but off any cadence.
  StepDetector det;
  run_pulses(det, random_times(5, 0.25f, 0.5f, 1.0f, 41.0f), 8.0f, 0.02f, 42.0f);
  EXPECT_LE(det.state().total, 6u) << "irregular tapping counted as a walk";
}

TEST(StepDetector, NothingFromAShake) {
  // A phone shaken in the hand at 5 Hz, +-20 m/s^2: above the step band. Its
  // lobes 0.2 s apart merge into candidates 0.4 s apart, which the half-step
  // autocorrelation rejects (the signal repeats between them).
  StepDetector det;
  const auto events = run(det, 100.0f, 10.0f, [](float t) {
    return (t > 2.0f && t < 8.0f) ? 20.0f * std::sin(2.0f * kPi * 5.0f * t) : 0.0f;
  });
  EXPECT_EQ(det.state().total, 0u);
}

TEST(StepDetector, GapEndsTheWalkAndResetClearsTheCount) {
  StepDetector det;
  Gait g;
  g.steps = 200;
  run(det, 100.0f, 30.0f, [&](float t) { return g.extra(t); });
  ASSERT_TRUE(det.state().walking);
  const uint32_t total = det.state().total;
  det.on_gap(0);
  EXPECT_FALSE(det.state().walking);
  EXPECT_EQ(det.state().total, total);
  det.reset();
  EXPECT_EQ(det.state().total, 0u);
  EXPECT_EQ(det.state().distance_m, 0.0f);
}

TEST(StepDetector, StateFitsTheFirmwareBudget) {
  // Issue 10: state under 2 KiB; at most 900 B so that a pedometer-only
  // firmware build fits in 2 KiB of RAM. That build has no attitude filter
  // (KINEMA_WITH_ATTITUDE=0) and so no swing ring; the firmware test measures
  // its RAM.
  EXPECT_LE(sizeof(StepDetector), 2048u);
#if KINEMA_WITH_ATTITUDE
  EXPECT_LE(sizeof(StepDetector) - sizeof(StepSwingRing), 900u);
#else
  EXPECT_LE(sizeof(StepDetector), 900u);
#endif
}

}  // namespace
}  // namespace kinema
