// StepDetector through the pipeline on kinema's simulator: the walk_pocket
// scenario (exactly 90 steps, with gyroscope: the fused vertical signal, and
// without: the magnitude) and motions without steps.
#include <gtest/gtest.h>

#include <string>

#include "drivers/sim/motion_simulator.hpp"
#include "engine/pipeline.hpp"
#include "features/step_detector.hpp"
#include "tests/drivers/sim_feed.hpp"

namespace kinema {
namespace {

constexpr int kWalkSteps = 90;
constexpr int kTolerance = 3;
constexpr int64_t kMaxDelayUs = 500000;

struct Result {
  uint32_t total = 0;
  int events = 0;
  int64_t worst_delay_us = 0;
};

Result run(const std::string& scenario, bool gyro) {
  Pipeline p;
  StepDetector det;
  p.add_detector(&det);
  Result r;
  sim::SimSettings s;
  std::string error;
  const bool ok = sim::simulate(scenario, s, [&](const sim::SimFrame& f) {
    test::push_sim_frame(p, f, gyro, /*baro=*/false);
    Event e[8];
    size_t n;
    while ((n = p.poll(e, 8)) > 0) {
      for (size_t i = 0; i < n; ++i) {
        if (e[i].cls != EventClass::kStep) continue;
        ++r.events;
        r.worst_delay_us = std::max(r.worst_delay_us, e[i].t_emit_us - e[i].t_us);
      }
    }
  }, &error);
  EXPECT_TRUE(ok) << error;
  r.total = det.state().total;
  return r;
}

// With a gyroscope the detector uses the world vertical acceleration. In a
// pocket the thigh swing (+-25 deg, the phone 0.2 m below the hip) puts more
// horizontal than vertical energy into it, so the vertical-over-horizontal
// check alone never confirmed this walk; the walking gate now also accepts a
// bounce that is large against the device's rotation with a horizontal excess
// a limb's swing of that rotation can make (StepDetectorSettings).
TEST(StepDetectorSim, WalkPocketFused) {
  const Result r = run("walk_pocket", true);
  EXPECT_NEAR(static_cast<int>(r.total), kWalkSteps, kTolerance);
  EXPECT_LE(r.worst_delay_us, kMaxDelayUs);
}

TEST(StepDetectorSim, WalkPocketAccelerometerOnly) {
  const Result r = run("walk_pocket", false);
  EXPECT_NEAR(static_cast<int>(r.total), kWalkSteps, kTolerance);
  EXPECT_LE(r.worst_delay_us, kMaxDelayUs);
}

TEST(StepDetectorSim, NoStepsWithoutWalking) {
  for (const char* scenario : {"still", "rotate_x", "rotate_z", "shake", "lift"}) {
    SCOPED_TRACE(scenario);
    EXPECT_EQ(run(scenario, true).total, 0u);
    EXPECT_EQ(run(scenario, false).total, 0u);
  }
}

}  // namespace
}  // namespace kinema
