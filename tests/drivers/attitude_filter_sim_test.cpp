// The attitude filter and pipeline on the simulator's scenarios with its
// realistic default sensor errors (noise, bias and drift, scale, misalignment,
// hard iron, baro noise, time jitter), over several seeds: bias at rest,
// attitude after rotations, attitude while walking, altitude in a lift.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "drivers/sim/motion_simulator.hpp"
#include "engine/pipeline.hpp"
#include "tests/engine/test_samples.hpp"

namespace kinema {
namespace {

constexpr uint64_t kSeeds[] = {1, 2, 3, 4};

/// Runs `scenario` through a Pipeline the way the CLI replays a log (baro
/// before IMU in a shared row) and calls `on_frame` after each frame.
void run_scenario(const std::string& scenario, const sim::SimSettings& settings,
                  const std::function<void(const sim::SimFrame&, const Pipeline&)>& on_frame) {
  sim::MotionSimulator simulator;
  std::string error;
  ASSERT_TRUE(simulator.init(scenario, settings, &error)) << error;
  Pipeline pipeline;
  Event events[Pipeline::kQueueCapacity];
  sim::SimFrame f;
  while (simulator.next(f)) {
    const log::LogRow& row = f.row;
    if (f.baro) {
      ASSERT_TRUE(pipeline.push_baro({row.t_us, static_cast<float>(row.pressure_hpa)}));
    }
    if (f.imu) {
      ImuSample s;
      s.t_us = row.t_us;
      s.accel_mps2 = row.accel_mps2;
      s.gyro_rps = row.gyro_rps;
      s.has_mag = row.has_mag;
      s.mag_ut = row.mag_ut;
      ASSERT_TRUE(pipeline.push_imu(s));
    }
    while (pipeline.poll(events, Pipeline::kQueueCapacity) > 0) {
    }
    on_frame(f, pipeline);
  }
}

void run_scenario(const std::string& scenario, uint64_t seed,
                  const std::function<void(const sim::SimFrame&, const Pipeline&)>& on_frame) {
  sim::SimSettings settings;  // realistic errors by default
  settings.seed = seed;
  run_scenario(scenario, settings, on_frame);
}

double seconds(const sim::SimFrame& f) { return f.row.t_s; }

TEST(AttitudeFilterSim, StillBiasConvergesToTheGyroscopeBias) {
  constexpr double kTolerance_rps = 0.002;
  // Reference: the mean gyroscope reading (true rate 0) over the last seconds;
  // the simulated bias drifts, so the mean is taken close to the end.
  constexpr double kReferenceFrom_s = 50.0;
  for (const uint64_t seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Vec3 last_bias_rps;
    double sum[3] = {0.0, 0.0, 0.0};
    int n = 0;
    bool at_rest = false;
    run_scenario("still", seed, [&](const sim::SimFrame& f, const Pipeline& p) {
      if (!f.imu) return;
      last_bias_rps = p.attitude_filter().bias_rps();
      at_rest = p.at_rest();
      if (seconds(f) < kReferenceFrom_s) return;
      sum[0] += f.row.gyro_rps.x - f.true_gyro_rps.x;
      sum[1] += f.row.gyro_rps.y - f.true_gyro_rps.y;
      sum[2] += f.row.gyro_rps.z - f.true_gyro_rps.z;
      ++n;
    });
    ASSERT_GT(n, 0);
    EXPECT_NEAR(last_bias_rps.x, sum[0] / n, kTolerance_rps);
    EXPECT_NEAR(last_bias_rps.y, sum[1] / n, kTolerance_rps);
    EXPECT_NEAR(last_bias_rps.z, sum[2] / n, kTolerance_rps);
    EXPECT_TRUE(at_rest);
  }
}

class RotationSim : public ::testing::TestWithParam<const char*> {};

test::AttitudeError final_error(const std::string& scenario, const sim::SimSettings& settings) {
  test::AttitudeError last;
  run_scenario(scenario, settings, [&](const sim::SimFrame& f, const Pipeline& p) {
    if (f.imu) last = test::attitude_error(p.attitude(), f.row.true_q);
  });
  return last;
}

// The engine does not calibrate the magnetometer: the simulator's default
// hard-iron offset (5 uT against a 24 uT horizontal field) turns the measured
// north by up to ~12 deg, and the 9-axis heading with it. So the inclination
// is checked with every default error, the whole attitude with all of them
// but the hard iron.
TEST_P(RotationSim, FinalInclinationIsWithinTwoDegrees) {
  constexpr double kTolerance_deg = 2.0;
  for (const uint64_t seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    sim::SimSettings settings;
    settings.seed = seed;
    EXPECT_LT(final_error(GetParam(), settings).inclination_deg, kTolerance_deg);
  }
}

TEST_P(RotationSim, FinalAttitudeIsWithinTwoDegreesWithoutHardIron) {
  constexpr double kTolerance_deg = 2.0;
  for (const uint64_t seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    sim::SimSettings settings;
    settings.seed = seed;
    settings.errors.mag_hard_iron_ut = 0.0;
    EXPECT_LT(final_error(GetParam(), settings).total_deg, kTolerance_deg);
  }
}

INSTANTIATE_TEST_SUITE_P(AttitudeFilterSim, RotationSim,
                         ::testing::Values("rotate_x", "rotate_y", "rotate_z"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param);
                         });

TEST(AttitudeFilterSim, WalkPocketInclinationAndHeadingRms) {
  constexpr double kInclinationRms_deg = 3.0;
  constexpr double kHeadingRms_deg = 10.0;
  for (const uint64_t seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    test::Rms inclination, heading;
    run_scenario("walk_pocket", seed, [&](const sim::SimFrame& f, const Pipeline& p) {
      if (!f.imu) return;
      const test::AttitudeError e = test::attitude_error(p.attitude(), f.row.true_q);
      inclination.add(e.inclination_deg);
      heading.add(e.heading_deg);
    });
    ASSERT_GT(inclination.count(), 0u);
    EXPECT_LT(inclination.value(), kInclinationRms_deg);
    EXPECT_LT(heading.value(), kHeadingRms_deg);
  }
}

TEST(AttitudeFilterSim, LiftAltitudeRisesTwelveMetres) {
  constexpr double kRise_m = 12.0;  // 4 floors of 3 m
  constexpr double kTolerance_m = 1.0;
  // Rest windows of the scenario (0-5 s below, 17.5-27.5 s at the top), kept
  // clear of the ramps; the mean over each beats the barometer noise down.
  constexpr double kBottomFrom_s = 0.5, kBottomTo_s = 4.5;
  constexpr double kTopFrom_s = 18.5, kTopTo_s = 27.0;
  for (const uint64_t seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    double bottom_sum_m = 0.0, top_sum_m = 0.0;
    int bottom_n = 0, top_n = 0;
    run_scenario("lift", seed, [&](const sim::SimFrame& f, const Pipeline& p) {
      if (!f.baro) return;
      const double t_s = seconds(f);
      if (t_s >= kBottomFrom_s && t_s < kBottomTo_s) { bottom_sum_m += p.altitude_m(); ++bottom_n; }
      if (t_s >= kTopFrom_s && t_s < kTopTo_s) { top_sum_m += p.altitude_m(); ++top_n; }
    });
    ASSERT_GT(bottom_n, 0);
    ASSERT_GT(top_n, 0);
    EXPECT_NEAR(top_sum_m / top_n - bottom_sum_m / bottom_n, kRise_m, kTolerance_m);
  }
}

}  // namespace
}  // namespace kinema
