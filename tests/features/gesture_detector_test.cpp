// GestureDetector on synthetic accelerometer streams: a flick along each axis
// gives its direction, a shake one shake, stillness and a steady rhythm of
// steps nothing; sensitivity scales the thresholds.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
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

/// Runs `accel(t)` (device frame, gravity on +z added) for `seconds`.
std::vector<Event> run(GestureDetector& d, const std::function<Vec3(float)>& accel, float seconds) {
  Collect sink;
  ImuSample s;
  s.has_gyro = false;
  ImuFrame f;
  f.sample = &s;
  f.dt_s = 1.0f / kRate_hz;
  f.fused = false;
  const int n = static_cast<int>(seconds * kRate_hz);
  for (int i = 0; i < n; ++i) {
    const float t = static_cast<float>(i) / kRate_hz;
    s.t_us = static_cast<int64_t>(i) * 10000;
    s.accel_mps2 = accel(t) + Vec3{0.0f, 0.0f, kG};
    d.on_imu(f, sink);
  }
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

TEST(GestureDetector, StateIsSmall) { EXPECT_LT(sizeof(GestureDetector), 2048u); }

}  // namespace
}  // namespace kinema
