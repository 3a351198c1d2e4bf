// GestureDetector through the pipeline on kinema's simulator: the shake
// scenario gives exactly one shake (at its start, with its duration) and no
// flick; walking, stairs and lifts give no gesture at all; with and without
// the gyroscope.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "drivers/sim/motion_simulator.hpp"
#include "engine/pipeline.hpp"
#include "features/gesture_detector.hpp"
#include "tests/drivers/sim_feed.hpp"

namespace kinema {
namespace {

constexpr double kShakeStart_s = 5.0;  // the shake scenario's description
constexpr double kShakeLength_s = 1.5;
constexpr double kStartTolerance_s = 0.25;
constexpr double kLengthTolerance_s = 0.4;

std::vector<Event> gestures(const std::string& scenario, bool gyro, uint64_t seed = 1) {
  Pipeline p;
  GestureDetector det;
  p.add_detector(&det);
  std::vector<Event> out;
  auto drain = [&]() {
    Event e[8];
    size_t n;
    while ((n = p.poll(e, 8)) > 0) {
      for (size_t i = 0; i < n; ++i) {
        if (e[i].cls == EventClass::kGesture) out.push_back(e[i]);
      }
    }
  };
  sim::SimSettings s;
  s.seed = seed;
  s.baro_rate_hz = 0.0;
  std::string error;
  const bool ok = sim::simulate(scenario, s, [&](const sim::SimFrame& f) {
    test::push_sim_frame(p, f, gyro, /*baro=*/false);
    drain();
  }, &error);
  EXPECT_TRUE(ok) << error;
  p.finish();
  drain();
  return out;
}

class GestureSim : public ::testing::TestWithParam<bool> {};

TEST_P(GestureSim, ShakeScenarioIsExactlyOneShake) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const std::vector<Event> ev = gestures("shake", GetParam(), seed);
    ASSERT_EQ(ev.size(), 1u) << "seed " << seed;
    EXPECT_EQ(ev[0].gesture.kind, GestureKind::kShake);
    EXPECT_NEAR(ev[0].t_us * 1e-6, kShakeStart_s, kStartTolerance_s);
    EXPECT_NEAR(ev[0].gesture.duration_ms * 1e-3, kShakeLength_s, kLengthTolerance_s);
    // Emitted once the episode is over, not while it was still going on.
    EXPECT_GE(ev[0].t_emit_us * 1e-6, kShakeStart_s + kShakeLength_s - kLengthTolerance_s);
  }
}

TEST_P(GestureSim, WalkingStairsAndLiftsAreSilent) {
  for (const char* scenario : {"walk_pocket", "stairs_up", "stairs_down", "lift", "lift_tall", "lift_slow"}) {
    const std::vector<Event> ev = gestures(scenario, GetParam());
    std::string what;
    for (const Event& e : ev) {
      what += std::string(" ") + (e.gesture.kind == GestureKind::kShake ? "shake" : "flick") + "@" +
              std::to_string(e.t_us * 1e-6);
    }
    EXPECT_TRUE(ev.empty()) << scenario << ":" << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Gyro, GestureSim, ::testing::Bool());

}  // namespace
}  // namespace kinema
