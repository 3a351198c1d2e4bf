// VerticalMotion through the pipeline on kinema's simulator: stairs up and
// down (step rhythm, landings), lifts of different heights and speeds with
// waiting at the doors, with the barometer noise of the issue (0.1 hPa) and a
// weather drift of 1 hPa per hour. Stairs versus lift must come from the
// motion, floors be counted and the altitude change be right; a device lying
// still through the weather drift must stay level.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "drivers/sim/motion_simulator.hpp"
#include "engine/pipeline.hpp"
#include "features/vertical_motion.hpp"

namespace kinema {
namespace {

constexpr double kIssueBaroNoise_hpa = 0.1;
constexpr double kWeatherTrend_hpa_per_h = 1.0;
/// Altitude change tolerance, m (0.1 hPa of reading noise is 0.85 m; the
/// averages over the rests bring it to about 0.2 m; a floor is 3 m).
constexpr double kAltitudeTolerance_m = 0.5;
/// Every scenario here starts with this long at rest, s; the start altitude
/// is the fused one averaged from kSettle_s to then, the end altitude that
/// of the last kTailSamples barometer-and-IMU rows (the final 2 s of rest).
constexpr double kRestBefore_s = 5.0;
constexpr double kSettle_s = 1.0;
constexpr size_t kTailSamples = 250;

struct Result {
  std::vector<Event> vertical;  ///< VERTICAL events
  int floors = 0;               ///< net FLOOR deltas
  double start_altitude_m = 0.0, end_altitude_m = 0.0;  ///< fused, first and last sample
  bool any_via_wrong = false;
};

Result run(const std::string& scenario, bool gyro, uint64_t seed = 1, double duration_s = 0.0) {
  Pipeline p;
  VerticalMotion det;
  p.add_detector(&det);
  Result r;
  sim::SimSettings s;
  s.seed = seed;
  s.duration_s = duration_s;
  s.errors.baro_noise_hpa = kIssueBaroNoise_hpa;
  s.errors.baro_trend_hpa_per_h = kWeatherTrend_hpa_per_h;
  auto drain = [&]() {
    Event e[8];
    size_t n;
    while ((n = p.poll(e, 8)) > 0) {
      for (size_t i = 0; i < n; ++i) {
        if (e[i].cls == EventClass::kVertical) r.vertical.push_back(e[i]);
        if (e[i].cls == EventClass::kFloor) r.floors += e[i].floor.delta;
      }
    }
  };
  double start_sum_m = 0.0;
  int start_n = 0;
  std::vector<double> tail_m(kTailSamples, 0.0);
  size_t tail_i = 0;
  size_t tail_n = 0;
  std::string error;
  const bool ok = sim::simulate(scenario, s, [&](const sim::SimFrame& f) {
    if (f.imu) {
      ImuSample x;
      x.t_us = f.row.t_us;
      x.accel_mps2 = f.row.accel_mps2;
      x.has_gyro = gyro;
      x.gyro_rps = f.row.gyro_rps;
      p.push_imu(x);
    }
    if (f.baro) p.push_baro(BaroSample{f.row.t_us, static_cast<float>(f.row.pressure_hpa)});
    drain();
    if (det.has_altitude()) {
      // From the end of the scenarios' 5 s of rest (the filter has settled)
      // to the last sample.
      if (f.row.t_s >= kSettle_s && f.row.t_s <= kRestBefore_s) {
        start_sum_m += det.altitude_m();
        ++start_n;
      }
      tail_m[tail_i++ % kTailSamples] = det.altitude_m();
      ++tail_n;
    }
  }, &error);
  EXPECT_TRUE(ok) << error;
  p.finish();
  drain();
  r.start_altitude_m = start_n > 0 ? start_sum_m / start_n : 0.0;
  double tail_sum_m = 0.0;
  const size_t kept = std::min(tail_n, kTailSamples);
  for (size_t i = 0; i < kept; ++i) tail_sum_m += tail_m[i];
  r.end_altitude_m = kept > 0 ? tail_sum_m / static_cast<double>(kept) : 0.0;
  return r;
}

/// The moves reported: (state, via) of every ascending or descending event.
std::vector<std::pair<VerticalState, VerticalVia>> moves(const Result& r) {
  std::vector<std::pair<VerticalState, VerticalVia>> out;
  for (const Event& e : r.vertical) {
    if (e.vertical.state != VerticalState::kLevel) out.emplace_back(e.vertical.state, e.vertical.via);
  }
  return out;
}

struct Case {
  const char* scenario;
  VerticalState state;
  VerticalVia via;
  int floors;
  double rise_m;
};

class VerticalSim : public ::testing::TestWithParam<std::tuple<Case, bool>> {};

TEST_P(VerticalSim, DirectionMeansFloorsAndAltitude) {
  const Case c = std::get<0>(GetParam());
  const bool gyro = std::get<1>(GetParam());
  for (uint64_t seed : {1u, 2u, 3u}) {
    const Result r = run(c.scenario, gyro, seed);
    const auto m = moves(r);
    ASSERT_FALSE(m.empty()) << c.scenario << " seed " << seed;
    // Every reported move has the scenario's direction; the last word on
    // the means (it is re-judged as the move goes on) is the right one.
    for (const auto& mv : m) EXPECT_EQ(mv.first, c.state) << c.scenario << " seed " << seed;
    EXPECT_EQ(m.back().second, c.via) << c.scenario << " seed " << seed << " gyro " << gyro;
    std::string trace;
    for (const Event& e : r.vertical) {
      trace += " " + std::to_string(static_cast<int>(e.vertical.state)) + "@" + std::to_string(e.t_us * 1e-6) + ":" +
               std::to_string(e.vertical.altitude_m);
    }
    EXPECT_EQ(r.floors, c.floors) << c.scenario << " seed " << seed << trace;
    // The weather trend adds about 1 hPa/h * duration to the pressure (a
    // descent of 8.5 m/h) that no detector can tell from a slow move.
    EXPECT_NEAR(r.end_altitude_m - r.start_altitude_m, c.rise_m, kAltitudeTolerance_m)
        << c.scenario << " seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, VerticalSim,
    ::testing::Combine(::testing::Values(Case{"stairs_up", VerticalState::kAscending, VerticalVia::kStairs, 2, 6.8},
                                         Case{"stairs_down", VerticalState::kDescending, VerticalVia::kStairs, -2, -6.8},
                                         // 31.5 m is 10.5 of the detector's 3 m floors.
                                         Case{"lift_tall", VerticalState::kAscending, VerticalVia::kElevator, 10, 31.5},
                                         Case{"lift_slow", VerticalState::kDescending, VerticalVia::kElevator, -1, -3.4}),
                       ::testing::Bool()));

TEST(VerticalSim, LiftUpThenDownGivesBoth) {
  const auto m = moves(run("lift", true));
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].first, VerticalState::kAscending);
  EXPECT_EQ(m[1].first, VerticalState::kDescending);
}

TEST(VerticalSim, StillThroughWeatherDriftStaysLevel) {
  // Ten minutes on a table while the weather moves the pressure by 1 hPa/h
  // (8.5 m/h of apparent descent) and the barometer reads 0.1 hPa of noise.
  const Result r = run("still", true, 1, 600.0);
  EXPECT_TRUE(moves(r).empty()) << moves(r).size() << " false moves";
  EXPECT_EQ(r.floors, 0);
}

}  // namespace
}  // namespace kinema
