// GestureDetector on synthetic accelerometer streams: a flick along each axis
// gives its direction, a shake one shake, stillness and a steady rhythm of
// steps nothing; sensitivity scales the thresholds.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "features/gesture_detector.hpp"

namespace kinema {
namespace {

constexpr float kRate_hz = 100.0f;
constexpr float kG = 9.81f;
constexpr float kPi = 3.14159265f;

struct Collect final : EventSink {
  std::vector<Event> events;
  void emit(const Event& e) override { events.push_back(e); }
};

/// Feeds `accel(t)` (device frame, gravity included) at kRate_hz from t = 0
/// for `seconds`; returns the time after the last sample, us. With
/// `fused_gravity` the frames carry it as the attitude filter's gravity (a
/// device with a gyroscope, at rest in that attitude).
int64_t feed(GestureDetector& d, EventSink& sink, const std::function<Vec3(float)>& accel, float seconds,
             const Vec3* fused_gravity = nullptr) {
  ImuSample s;
  s.has_gyro = fused_gravity != nullptr;
  ImuFrame f;
  f.sample = &s;
  f.dt_s = 1.0f / kRate_hz;
  f.fused = fused_gravity != nullptr;
  if (fused_gravity != nullptr) f.gravity_device_mps2 = *fused_gravity;
  const int n = static_cast<int>(seconds * kRate_hz);
  for (int i = 0; i < n; ++i) {
    s.t_us = static_cast<int64_t>(i) * 10000;
    s.accel_mps2 = accel(static_cast<float>(i) / kRate_hz);
    d.on_imu(f, sink);
  }
  return static_cast<int64_t>(n) * 10000;
}

/// Gravity's reaction in the device frame: lying flat (+z up), or held in a
/// hand to point, its front raised 20 deg.
const Vec3 kGravityFlat{0.0f, 0.0f, kG};
const Vec3 kGravityHeld{0.0f, -kG * std::sin(20.0f * kPi / 180.0f), kG * std::cos(20.0f * kPi / 180.0f)};

/// Runs `accel(t)` (device frame, gravity `gravity` added) for `seconds`.
std::vector<Event> run(GestureDetector& d, const std::function<Vec3(float)>& accel, float seconds,
                       const Vec3& gravity = kGravityHeld) {
  Collect sink;
  feed(d, sink, [&](float t) { return accel(t) + gravity; }, seconds);
  return sink.events;
}

/// A move along `axis` with sign `sign`: one period of a sine of acceleration
/// (push, then brake) of `peak` m/s^2 lasting `length_s`, starting at t0.
Vec3 move(float t, int axis, float sign, float peak = 15.0f, float t0 = 1.0f, float length_s = 0.3f) {
  float a = 0.0f;
  if (t >= t0 && t < t0 + length_s) a = sign * peak * std::sin(2.0f * kPi * (t - t0) / length_s);
  Vec3 v;
  if (axis == 0) v.x = a;
  if (axis == 1) v.y = a;
  if (axis == 2) v.z = a;
  return v;
}

TEST(GestureDetector, FlickAlongEachAxisGivesItsDirection) {
  const Direction expected[3][2] = {{Direction::kPosX, Direction::kNegX},
                                    {Direction::kPosY, Direction::kNegY},
                                    {Direction::kPosZ, Direction::kNegZ}};
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < 2; ++k) {
      const float sign = k == 0 ? 1.0f : -1.0f;
      GestureDetector d;
      const auto ev = run(d, [&](float t) { return move(t, axis, sign); }, 3.0f);
      ASSERT_EQ(ev.size(), 1u) << "axis " << axis << " sign " << sign;
      EXPECT_EQ(ev[0].gesture.kind, GestureKind::kFlick);
      EXPECT_EQ(ev[0].gesture.direction, expected[axis][k]) << "axis " << axis << " sign " << sign;
      EXPECT_NEAR(ev[0].t_us * 1e-6, 1.0, 0.1);  // t is the start of the move
    }
  }
}

TEST(GestureDetector, MoveUpFromALevelRestIsAPickUpNotAFlick) {
  // The same quick push and brake up along z: from a device lying flat it is
  // the device leaving the table, from a hand (tilted 20 deg) a flick. A move
  // down from flat is still a flick (a level hand moves down; the rule only
  // takes the move a device lying on a surface makes when picked up).
  const auto up = [](float t) { return move(t, 2, 1.0f); };
  GestureDetector lying;
  EXPECT_TRUE(run(lying, up, 3.0f, kGravityFlat).empty());
  GestureDetector held;
  const auto ev = run(held, up, 3.0f, kGravityHeld);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].gesture.direction, Direction::kPosZ);
  // Just past the level angle the move counts again; 0 turns the rule off.
  const float past_rad = 8.0f * kPi / 180.0f;
  GestureDetector tilted;
  EXPECT_EQ(run(tilted, up, 3.0f, Vec3{kG * std::sin(past_rad), 0.0f, kG * std::cos(past_rad)}).size(), 1u);
  GestureDetectorSettings off;
  off.flick_lift_level_deg = 0.0f;
  GestureDetector no_rule(off);
  EXPECT_EQ(run(no_rule, up, 3.0f, kGravityFlat).size(), 1u);
  GestureDetector down;
  const auto ev_down = run(down, [](float t) { return move(t, 2, -1.0f); }, 3.0f, kGravityFlat);
  ASSERT_EQ(ev_down.size(), 1u);
  EXPECT_EQ(ev_down[0].gesture.direction, Direction::kNegZ);
  // With a gyroscope the attitude's gravity is taken out first; the rest
  // attitude still tells lying from held.
  for (const Vec3& gravity : {kGravityFlat, kGravityHeld}) {
    GestureDetector fused;
    Collect sink;
    feed(fused, sink, [&](float t) { return up(t) + gravity; }, 3.0f, &gravity);
    EXPECT_EQ(sink.events.size(), gravity.z == kG ? 0u : 1u) << "gravity on z " << gravity.z;
  }
}

TEST(GestureDetector, ShakeIsOneShakeEpisode) {
  GestureDetector d;
  // 4 Hz, 20 m/s^2 along x for 1.5 s.
  const auto ev = run(d, [](float t) {
    return (t >= 1.0f && t < 2.5f) ? Vec3{20.0f * std::sin(2.0f * kPi * 4.0f * (t - 1.0f)), 0.0f, 0.0f} : Vec3{};
  }, 4.0f);
  int shakes = 0;
  for (const Event& e : ev) shakes += e.gesture.kind == GestureKind::kShake;
  EXPECT_EQ(shakes, 1);
  ASSERT_FALSE(ev.empty());
  const Event* shake = nullptr;
  for (const Event& e : ev) {
    if (e.gesture.kind == GestureKind::kShake) shake = &e;
  }
  ASSERT_NE(shake, nullptr);
  EXPECT_NEAR(shake->t_us * 1e-6, 1.0, 0.1);
  EXPECT_GT(shake->gesture.intensity, 5.0f);
  EXPECT_GT(shake->gesture.duration_ms, 0);
}

TEST(GestureDetector, StillnessAndStepsAreSilent) {
  GestureDetector d;
  EXPECT_TRUE(run(d, [](float) { return Vec3{}; }, 10.0f).empty());
  // Walking: 2 Hz vertical bounce of 4 m/s^2 with a 1 Hz sway of 2 m/s^2, for a minute.
  GestureDetector w;
  const auto ev = run(w, [](float t) {
    return Vec3{2.0f * std::sin(2.0f * kPi * 1.0f * t), 0.0f, 4.0f * std::sin(2.0f * kPi * 2.0f * t)};
  }, 60.0f);
  EXPECT_TRUE(ev.empty()) << ev.size() << " gestures while walking";
}

/// The acceleration along y whose 1 Hz high-passed value (what the detector
/// reads) is `lin(t)`: lin plus its integral over the high-pass's time
/// constant (the slow part the filter takes out). Called in time order.
std::function<Vec3(float)> highpassed_y(const std::function<float(float)>& lin) {
  const float tau_s = 1.0f / (2.0f * kPi);
  auto integral = std::make_shared<float>(0.0f);
  return [=](float t) {
    const float a = lin(t);
    *integral += a / kRate_hz;
    return Vec3{0.0f, a + *integral / tau_s, 0.0f};
  };
}

TEST(GestureDetector, SmoothStartUnderTheTriggerIsNotTheBackground) {
  // A still hand, then a move along +y whose start swells to 2.5 m/s^2,
  // between the dead band and the trigger, for 0.6 s before the push-brake
  // (as move_away_from_screen-z0999 does): the stillness is judged before
  // the hand left the dead band, so the move's own start does not veto it
  // (measured up to the trigger, its RMS is above the 1 m/s^2 limit).
  const auto lin = [](float t) {
    if (t < 1.0f) return 0.0f;
    if (t < 1.6f) return 2.5f * std::fmin(1.0f, (t - 1.0f) / 0.2f);
    if (t < 1.9f) return 2.5f + 15.0f * std::sin(2.0f * kPi * (t - 1.6f) / 0.3f);
    return 2.5f * std::fmax(0.0f, 1.0f - (t - 1.9f) / 0.2f);
  };
  GestureDetector d;
  const auto ev = run(d, highpassed_y(lin), 5.5f);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].gesture.kind, GestureKind::kFlick);
  EXPECT_EQ(ev[0].gesture.direction, Direction::kPosY);
  // The same move made from a hand that kept trembling up to it (3 Hz,
  // 2.5 m/s^2 on x, under the trigger, in and out of the dead band six
  // times a second): that is a background, and no flick.
  GestureDetector shaky;
  const auto smooth = highpassed_y(lin);
  const auto tremble = [&](float t) {
    return smooth(t) + Vec3{t < 1.6f ? 2.5f * std::sin(2.0f * kPi * 3.0f * t) : 0.0f, 0.0f, 0.0f};
  };
  EXPECT_TRUE(run(shaky, tremble, 5.5f).empty());
}

/// Consecutive half-sine lobes of alternating sign starting at t0 (the first
/// positive): lobe i has peak peaks[i], m/s^2, and length lengths[i], s.
float lobes(float t, float t0, const std::vector<float>& peaks, const std::vector<float>& lengths) {
  float start = t0, sign = 1.0f;
  for (size_t i = 0; i < peaks.size(); ++i, sign = -sign) {
    if (t >= start && t < start + lengths[i]) return sign * peaks[i] * std::sin(kPi * (t - start) / lengths[i]);
    start += lengths[i];
  }
  return 0.0f;
}

TEST(GestureDetector, FlickStandsOutFromTheBackground) {
  // A device jittering in a hand or a pocket: 5 Hz circles in the x-z plane
  // of RMS `rms` (inside the lobe dead band, so no lobes of their own), and a
  // burst along +y at 4 s. A sharp tap (10 m/s^2 for 0.05 s, a 4 m/s^2
  // rebound) changes the velocity by 0.32 m/s: a flick from a still hand,
  // none from 0.9 m/s^2 of jitter (0.35 s of it), where the move of a whole
  // arm (15 m/s^2 over 0.3 s, 1.4 m/s) still is one, up to the background's
  // ceiling of 1.1 m/s^2.
  const auto burst_in_jitter = [](float rms, bool tap) {
    return [=](float t) {
      const float w = 2.0f * kPi * 5.0f;
      // (0.98: the 1 Hz high-pass's gain at 5 Hz)
      Vec3 a = Vec3{rms * std::sin(w * t), 0.0f, rms * std::cos(w * t)} / 0.98f;
      if (!tap) return a + move(t, 1, 1.0f, 15.0f, 4.0f, 0.3f);
      const float u = t - 4.0f;
      if (u >= 0.0f && u < 0.05f) a.y = 10.0f * std::sin(kPi * u / 0.05f);
      if (u >= 0.05f && u < 0.1f) a.y = -4.0f * std::sin(kPi * (u - 0.05f) / 0.05f);
      return a;
    };
  };
  const auto flicks_plus_y = [](const std::vector<Event>& ev) {
    return ev.size() == 1 && ev[0].gesture.kind == GestureKind::kFlick && ev[0].gesture.direction == Direction::kPosY;
  };
  GestureDetector still_tap, jitter_tap, still_move, jitter_move, more_jitter_move, loud_move;
  EXPECT_TRUE(flicks_plus_y(run(still_tap, burst_in_jitter(0.0f, true), 5.5f)));
  EXPECT_TRUE(run(jitter_tap, burst_in_jitter(0.9f, true), 5.5f).empty());
  EXPECT_TRUE(flicks_plus_y(run(jitter_move, burst_in_jitter(0.9f, false), 5.5f)));
  EXPECT_TRUE(flicks_plus_y(run(more_jitter_move, burst_in_jitter(1.05f, false), 5.5f)));
  EXPECT_TRUE(run(loud_move, burst_in_jitter(1.2f, false), 5.5f).empty());  // past the ceiling
  GestureDetectorSettings off;
  off.flick_min_velocity_over_background_s = 0.0f;
  GestureDetector no_test(off);
  EXPECT_TRUE(flicks_plus_y(run(no_test, burst_in_jitter(0.9f, true), 5.5f)));
}

TEST(GestureDetector, LobesBothBeforeThePushAndAfterTheBrakeAreNoFlick) {
  // High-passed y: push (10 m/s^2) and brake (12 m/s^2), 0.12 s each, with a
  // lobe of 3.5 m/s^2 before the push (0.22 of the brake's area) and one
  // after the brake (0.28): each under significant_lobe_fraction, so the
  // lobe count passes, but together the velocity reverses twice, as in the
  // pick-ups of wiimote-gestures (+small, -big, +bigger, -medium). Either
  // outer lobe alone (a wind-up, a return) is still a flick along -y.
  const std::vector<float> lead_push_brake_return_peaks = {3.5f, 10.0f, 12.0f, 3.5f};
  const std::vector<float> lengths = {0.1f, 0.12f, 0.12f, 0.12f};
  const auto y = [&](std::vector<float> peaks, std::vector<float> lens, float t0) {
    return highpassed_y([=](float t) { return lobes(t, t0, peaks, lens); });
  };
  GestureDetector both;
  EXPECT_TRUE(run(both, y(lead_push_brake_return_peaks, lengths, 1.0f), 3.0f).empty());
  GestureDetectorSettings off;
  off.flick_outer_lobe_fraction = 0.0f;
  GestureDetector no_rule(off);
  const auto ev_off = run(no_rule, y(lead_push_brake_return_peaks, lengths, 1.0f), 3.0f);
  ASSERT_EQ(ev_off.size(), 1u);
  EXPECT_EQ(ev_off[0].gesture.direction, Direction::kNegY);
  // Lead, push, brake; the push the largest here, since the last lobe takes
  // the episode's quiet tail into its length (a slow lobe).
  GestureDetector wind_up;
  const auto ev_wind_up = run(wind_up, y({3.5f, 12.0f, 10.0f}, {0.1f, 0.12f, 0.12f}, 1.0f), 3.0f);
  ASSERT_EQ(ev_wind_up.size(), 1u);
  EXPECT_EQ(ev_wind_up[0].gesture.direction, Direction::kNegY);
  GestureDetector back;  // push, brake, return: negated, so the push is -y again
  const auto push_brake_return = y({10.0f, 12.0f, 3.5f}, {0.12f, 0.12f, 0.12f}, 1.0f);
  const auto ev_back = run(back, [&](float t) { return Vec3{0.0f, -push_brake_return(t).y, 0.0f}; }, 3.0f);
  ASSERT_EQ(ev_back.size(), 1u);
  EXPECT_EQ(ev_back[0].gesture.direction, Direction::kNegY);
}

TEST(GestureDetector, SensitivityScalesTheThresholds) {
  // A gentle flick (peak 4 m/s^2) is below the default threshold, above it at sensitivity 2.
  GestureDetector normal;
  EXPECT_TRUE(run(normal, [](float t) { return move(t, 0, 1.0f, 4.0f); }, 3.0f).empty());
  GestureDetectorSettings s;
  s.sensitivity = 2.0f;
  GestureDetector keen(s);
  const auto ev = run(keen, [](float t) { return move(t, 0, 1.0f, 4.0f); }, 3.0f);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].gesture.direction, Direction::kPosX);
}

TEST(GestureDetector, AnyRate) {
  // The same flick at 50 Hz and 400 Hz.
  for (float rate_hz : {50.0f, 400.0f}) {
    GestureDetector d;
    Collect sink;
    ImuSample s;
    ImuFrame f;
    f.sample = &s;
    f.dt_s = 1.0f / rate_hz;
    for (int i = 0; i < static_cast<int>(3.0f * rate_hz); ++i) {
      const float t = static_cast<float>(i) / rate_hz;
      s.t_us = static_cast<int64_t>(t * 1e6f);
      s.accel_mps2 = move(t, 1, -1.0f) + Vec3{0.0f, 0.0f, kG};
      d.on_imu(f, sink);
    }
    ASSERT_EQ(sink.events.size(), 1u) << rate_hz;
    EXPECT_EQ(sink.events[0].gesture.direction, Direction::kNegY) << rate_hz;
  }
}

TEST(GestureDetector, ShakeGivesNoFlickAndRealDuration) {
  GestureDetector d;
  const auto ev = run(d, [](float t) {
    return (t >= 1.0f && t < 2.5f) ? Vec3{20.0f * std::sin(2.0f * kPi * 4.0f * (t - 1.0f)), 0.0f, 0.0f} : Vec3{};
  }, 4.0f);
  ASSERT_EQ(ev.size(), 1u);  // no flick from its first half-cycle
  EXPECT_EQ(ev[0].gesture.kind, GestureKind::kShake);
  EXPECT_NEAR(ev[0].gesture.duration_ms * 1e-3, 1.5, 0.2);
  EXPECT_GE(ev[0].t_emit_us * 1e-6, 2.5);  // reported once the episode is over
}

TEST(GestureDetector, StreamEndingRightAfterAFlickReportsItOnEnd) {
  // The move ends 0.02 s before the stream: no quiet spell closes the
  // episode, on_end does.
  GestureDetector d;
  const auto ev = run(d, [](float t) { return move(t, 2, -1.0f); }, 1.32f);
  EXPECT_TRUE(ev.empty());
  Collect sink;
  d.on_end(1320000, sink);
  ASSERT_EQ(sink.events.size(), 1u);
  EXPECT_EQ(sink.events[0].gesture.kind, GestureKind::kFlick);
  EXPECT_EQ(sink.events[0].gesture.direction, Direction::kNegZ);
}

/// Runs `accel(t)` (device frame, gravity included) from t = 0 for `seconds`,
/// then ends the stream: a recording that may begin and end mid-gesture.
std::vector<Event> run_recording(const std::function<Vec3(float)>& accel, float seconds) {
  GestureDetector d;
  Collect sink;
  d.on_end(feed(d, sink, accel, seconds), sink);
  return sink.events;
}

int count(const std::vector<Event>& ev, GestureKind kind) {
  int n = 0;
  for (const Event& e : ev) n += e.gesture.kind == kind;
  return n;
}

TEST(GestureDetector, RecordingThatBeginsMidShakeIsAShake) {
  // 0.4 s of a 5 Hz, 25 m/s^2 shake along z, the recording starting an
  // eighth of a cycle in and stopping mid-swing (as wiimote-gestures'
  // shortest shake). The high-pass starts from the first samples' level, so
  // the first half-cycle keeps a fifth of its area; with the last one cut too,
  // only two whole half-cycles remain. Cut lobes count on their peaks.
  const auto ev = run_recording([](float t) {
    return Vec3{0.0f, 0.0f, kG + 25.0f * std::sin(2.0f * kPi * 5.0f * t + kPi / 4.0f)};
  }, 0.4f);
  EXPECT_EQ(count(ev, GestureKind::kShake), 1);
  EXPECT_EQ(count(ev, GestureKind::kFlick), 0);
}

TEST(GestureDetector, RecordingThatBeginsMidMoveIsStillAFlick) {
  // A cut lobe relaxes only the regularity of a shake's half-cycles: a move
  // under way when the recording starts (its push at its peak) is a flick,
  // not a shake.
  const auto ev = run_recording([](float t) {
    const float push_brake = t < 0.3f ? 15.0f * std::cos(2.0f * kPi * t / 0.3f) : 0.0f;
    return Vec3{push_brake, 0.0f, kG};
  }, 1.5f);
  EXPECT_EQ(count(ev, GestureKind::kShake), 0);
  EXPECT_EQ(count(ev, GestureKind::kFlick), 1);
}

TEST(GestureDetector, OneBadFirstSampleIsNoBurst) {
  // The first reading 7 m/s^2 short on z, the ones after at rest (as
  // move_away_from_screen-z0930 opens: 3.4, then 10-12 m/s^2), and a move
  // along +y right after. Started from that sample, the high-pass reads a
  // 7 m/s^2 step decaying over its time constant: a burst of its own, just
  // before the move, which the move then does not stand out from (and the
  // move is lost). From the median of the first three samples the stream is
  // still until the move, found alone and along +y.
  const auto still_then_move = [](float t) {
    Vec3 a = kGravityHeld + move(t, 1, 1.0f, 12.0f, 0.5f);
    if (t == 0.0f) a.z -= 7.0f;
    return a;
  };
  const auto ev = run_recording(still_then_move, 2.0f);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].gesture.kind, GestureKind::kFlick);
  EXPECT_EQ(ev[0].gesture.direction, Direction::kPosY);
  EXPECT_NEAR(ev[0].t_us * 1e-6, 0.5, 0.1);
  // Still throughout but for that sample: nothing at all.
  EXPECT_TRUE(run_recording([](float t) { return t == 0.0f ? kGravityHeld - Vec3{0.0f, 0.0f, 7.0f} : kGravityHeld; },
                            2.0f).empty());
}

TEST(GestureDetector, PushBrakeWithDecayingRingingIsOneFlickNoShake) {
  // A move that stops hard makes the hand and device ring: 6 Hz, starting at
  // 6 m/s^2 and dying in 0.15 s. The ringing is weaker than a shake's lobes,
  // so the episode stays one flick in the move's direction.
  GestureDetector d;
  const auto ev = run(d, [](float t) {
    Vec3 a = move(t, 0, 1.0f);
    const float after_s = t - 1.3f;
    if (after_s >= 0.0f && after_s < 0.6f) a.x += 6.0f * std::exp(-after_s / 0.15f) * std::sin(2.0f * kPi * 6.0f * after_s);
    return a;
  }, 3.0f);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].gesture.kind, GestureKind::kFlick);
  EXPECT_EQ(ev[0].gesture.direction, Direction::kPosX);
}

TEST(GestureDetector, GentleLiftWithTiltIsNoGesture) {
  // Picking the device up from a table: a 1.2 s lift along gravity (push and
  // brake of 5 m/s^2) while it turns 35 deg about x, so gravity moves from z
  // onto -y and the device comes to rest in the new orientation. Slow lobes
  // (quickness under flick_min_quickness_mps3): no flick.
  const float tilt_rad = 35.0f * kPi / 180.0f;
  const auto ev = run_recording([&](float t) {
    const float u = std::fmin(std::fmax((t - 1.0f) / 1.2f, 0.0f), 1.0f);  // progress of the lift
    const float angle = tilt_rad * (1.0f - std::cos(kPi * u)) / 2.0f;
    const float lift = (t >= 1.0f && t < 2.2f) ? 5.0f * std::sin(2.0f * kPi * u) : 0.0f;
    // Gravity's reaction plus the lift's acceleration along the world vertical, in the device frame.
    const float up = kG + lift;
    return Vec3{0.0f, -up * std::sin(angle), up * std::cos(angle)};
  }, 4.0f);
  EXPECT_TRUE(ev.empty()) << ev.size() << " gestures";
}

TEST(GestureDetector, StateIsSmall) { EXPECT_LT(sizeof(GestureDetector), 2048u); }

}  // namespace
}  // namespace kinema
