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
#include "engine/altitude.hpp"
#include "engine/pipeline.hpp"
#include "features/vertical_motion.hpp"
#include "tests/drivers/sim_feed.hpp"

namespace kinema {
namespace {

constexpr double kIssueBaroNoise_hpa = 0.1;
constexpr double kWeatherTrend_hpa_per_h = 1.0;
/// Altitude change tolerance, m (0.1 hPa of reading noise is 0.85 m; the
/// averages over the rests bring it to about 0.2 m; a floor is 3 m).
constexpr double kAltitudeTolerance_m = 0.5;
/// Every scenario here starts with this long at rest, s; the start altitude
/// is the fused one averaged from kSettle_s to then, the end altitude that
/// of the final kTail_s of rest (at least kTailReadings barometer periods).
constexpr double kRestBefore_s = 5.0;
constexpr double kSettle_s = 1.0;
constexpr double kTail_s = 2.0;
constexpr double kTailReadings = 4.0;
constexpr size_t kTailMaxSamples = 1024;  ///< rows kept for the tail (the IMU runs at 125 Hz)

/// The altitude change tolerance at a barometer rate, m: kAltitudeTolerance_m,
/// or, when the barometer is too slow for that, four standard deviations of
/// the difference between two means of the readings over the 4 s the start
/// and end are averaged on (1 Hz: 4 readings of 0.85 m each, 2.4 m; four,
/// as even a perfect average would pass three for all 36 runs at a rate
/// only 9 times in 10).
double altitude_tolerance_m(double baro_rate_hz) {
  constexpr double kSigmas = 4.0;
  const double reading_sd_m = pressure_altitude_m(1000.0f) - pressure_altitude_m(1000.0f + kIssueBaroNoise_hpa);
  const double readings = (kRestBefore_s - kSettle_s) * baro_rate_hz;
  return std::max(kAltitudeTolerance_m, kSigmas * reading_sd_m * std::sqrt(2.0 / readings));
}

struct Result {
  std::vector<Event> vertical;  ///< VERTICAL events
  int floors = 0;               ///< net FLOOR deltas
  double start_altitude_m = 0.0, end_altitude_m = 0.0;  ///< fused, first and last sample
  bool any_via_wrong = false;
};

using test::push_sim_frame;

/// The simulator seeds every scenario runs with (noise, biases, timing).
constexpr uint64_t kSeeds[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};

/// Barometer rate of the simulated runs unless a test says otherwise, Hz.
constexpr double kDefaultBaroRate_hz = 25.0;

Result run(const std::string& scenario, bool gyro, uint64_t seed = 1, double duration_s = 0.0,
           double baro_rate_hz = kDefaultBaroRate_hz, const std::vector<sim::PressurePulse>& pulses = {}) {
  Pipeline p;
  VerticalMotion det;
  p.add_detector(&det);
  Result r;
  sim::SimSettings s;
  s.seed = seed;
  s.duration_s = duration_s;
  s.baro_rate_hz = baro_rate_hz;
  s.pressure_pulses = pulses;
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
  std::vector<double> tail_m(kTailMaxSamples, 0.0), tail_t_s(kTailMaxSamples, 0.0);
  size_t tail_n = 0;
  std::string error;
  const bool ok = sim::simulate(scenario, s, [&](const sim::SimFrame& f) {
    push_sim_frame(p, f, gyro);
    drain();
    if (det.has_altitude()) {
      // From the end of the scenarios' 5 s of rest (the filter has settled)
      // to the last sample.
      if (f.row.t_s >= kSettle_s && f.row.t_s <= kRestBefore_s) {
        start_sum_m += det.altitude_m();
        ++start_n;
      }
      tail_m[tail_n % kTailMaxSamples] = det.altitude_m();
      tail_t_s[tail_n % kTailMaxSamples] = f.row.t_s;
      ++tail_n;
    }
  }, &error);
  EXPECT_TRUE(ok) << error;
  p.finish();
  drain();
  r.start_altitude_m = start_n > 0 ? start_sum_m / start_n : 0.0;
  double tail_sum_m = 0.0;
  size_t tail_used = 0;
  const size_t kept = std::min(tail_n, kTailMaxSamples);
  const double tail_s = std::max(kTail_s, kTailReadings / baro_rate_hz);
  const double last_t_s = kept > 0 ? tail_t_s[(tail_n - 1) % kTailMaxSamples] : 0.0;
  for (size_t i = 0; i < kept; ++i) {
    if (tail_t_s[i] < last_t_s - tail_s) continue;
    tail_sum_m += tail_m[i];
    ++tail_used;
  }
  r.end_altitude_m = tail_used > 0 ? tail_sum_m / static_cast<double>(tail_used) : 0.0;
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

/// What is wrong with one run of a scenario (empty: nothing).
std::string problems(const Case& c, const Result& r, double baro_rate_hz) {
  const auto m = moves(r);
  if (m.empty()) return " no move";
  std::string out;
  // Every reported move has the scenario's direction; the last word on
  // the means (it is re-judged as the move goes on) is the right one.
  for (const auto& mv : m) {
    if (mv.first != c.state) out += " a move the wrong way;";
  }
  if (m.back().second != c.via) out += " via " + std::to_string(static_cast<int>(m.back().second)) + ";";
  if (r.floors != c.floors) out += " floors " + std::to_string(r.floors) + ";";
  // The weather trend adds about 1 hPa/h * duration to the pressure (a
  // descent of 8.5 m/h) that no detector can tell from a slow move.
  const double change_m = r.end_altitude_m - r.start_altitude_m;
  if (!(std::abs(change_m - c.rise_m) <= altitude_tolerance_m(baro_rate_hz))) {
    out += " change " + std::to_string(change_m) + " m (start " + std::to_string(r.start_altitude_m) + ");";
  }
  if (out.empty()) return out;
  for (const Event& e : r.vertical) {
    out += " " + std::to_string(static_cast<int>(e.vertical.state)) + "@" + std::to_string(e.t_us * 1e-6) + ":" +
           std::to_string(e.vertical.altitude_m);
  }
  return out;
}

/// The scenarios, each with what it must give.
const Case kCases[] = {
    {"stairs_up", VerticalState::kAscending, VerticalVia::kStairs, 2, 6.8},
    {"stairs_down", VerticalState::kDescending, VerticalVia::kStairs, -2, -6.8},
    // 31.5 m is 10.5 of the detector's 3 m floors.
    {"lift_tall", VerticalState::kAscending, VerticalVia::kElevator, 10, 31.5},
    // 13.6 m is 4.5 floors: 4, not 5 (the filter overshoots a 1 m/s stop)
    {"lift_medium", VerticalState::kDescending, VerticalVia::kElevator, -4, -13.6},
    {"lift_slow", VerticalState::kDescending, VerticalVia::kElevator, -1, -3.4},
    // one floor of 3.4 m is one of the detector's 3 m floors
    {"stairs_up_fast", VerticalState::kAscending, VerticalVia::kStairs, 1, 3.4},
};

/// The problems of every seed of one scenario at one rate, with or without a
/// gyroscope, one line each; counts them into *failed.
std::string seed_problems(const Case& c, bool gyro, double baro_rate_hz, int* failed) {
  std::string report;
  for (uint64_t seed : kSeeds) {
    const std::string p = problems(c, run(c.scenario, gyro, seed, 0.0, baro_rate_hz), baro_rate_hz);
    if (p.empty()) continue;
    ++*failed;
    report += std::string("\n  ") + c.scenario + (gyro ? " gyro" : " accel only") + " seed " + std::to_string(seed) +
              ":" + p;
  }
  return report;
}

class VerticalSim : public ::testing::TestWithParam<std::tuple<Case, bool, double>> {};

TEST_P(VerticalSim, DirectionMeansFloorsAndAltitude) {
  // Phone barometers (25 Hz) and fast ones (50 Hz): every seed right.
  int failed = 0;
  const std::string report =
      seed_problems(std::get<0>(GetParam()), std::get<1>(GetParam()), std::get<2>(GetParam()), &failed);
  EXPECT_EQ(failed, 0) << report;
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, VerticalSim,
    ::testing::Combine(::testing::ValuesIn(kCases), ::testing::Bool(), ::testing::Values(kDefaultBaroRate_hz, 50.0)),
    [](const ::testing::TestParamInfo<VerticalSim::ParamType>& info) {
      const Case& c = std::get<0>(info.param);
      return std::string(c.scenario) + (std::get<1>(info.param) ? "_gyro_" : "_accel_only_") +
             std::to_string(static_cast<int>(std::get<2>(info.param))) + "Hz";
    });

TEST(VerticalSim, OneHertzBarometerScenarios) {
  // A barometer read once a second (0.85 m of noise per reading; a reading
  // per 0.3-2.5 m of a ride): every scenario, with and without a gyroscope,
  // every seed, 108 runs. A regression floor, not every run: with seeds 1-9
  // 3 fail (stairs_up 1 floor of 2 with a gyroscope, seed 7, its level
  // placed up the first flight; stairs_up_fast 0 floors of 1, seed 9, its
  // stop's mean 0.6 m low; lift_slow's start altitude 1.9 m high from its
  // first readings' noise; docs/notes/vertical.md, "Out of sample"). Before this
  // round 6 did (lift_medium 5 floors of its 4.5 twice, counted on the
  // readings waiting at the stop; stairs_up ended a flight early by the
  // readings' stop; stairs_up_fast by lift); before the round before, 9.
  constexpr int kMaxFailedRuns = 3;
  int failed = 0;
  std::string report;
  for (const Case& c : kCases) {
    for (bool gyro : {false, true}) report += seed_problems(c, gyro, 1.0, &failed);
  }
  EXPECT_LE(failed, kMaxFailedRuns) << report;
}

TEST(VerticalSim, OneHertzBarometerStillStaysLevel) {
  // A barometer read once a second with 0.1 hPa (0.85 m) of noise, ten
  // minutes on a table through the weather drift, with and without a
  // gyroscope: no move and no floor (the rides at 1 Hz are in the scenarios
  // above). Three times the scenarios' seeds: a false move is the worse
  // error, and the noise makes one only rarely (seeds 19, 20 and 26 did,
  // before a move had to change by more than that noise).
  constexpr double kRate_hz = 1.0;
  constexpr uint64_t kStillSeeds = 27;
  for (bool gyro : {false, true}) {
    for (uint64_t seed = 1; seed <= kStillSeeds; ++seed) {
      const Result still = run("still", gyro, seed, 600.0, kRate_hz);
      EXPECT_TRUE(moves(still).empty()) << "gyro " << gyro << " seed " << seed;
      EXPECT_EQ(still.floors, 0) << "gyro " << gyro << " seed " << seed;
    }
  }
}

TEST(VerticalSim, LiftUpThenDownGivesBoth) {
  const auto m = moves(run("lift", true));
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].first, VerticalState::kAscending);
  EXPECT_EQ(m[1].first, VerticalState::kDescending);
}

TEST(VerticalSim, DoorsWhileWaitingAreNoMove) {
  // lift_slow waits 7.8-13.8 s for the doors and 22.6-28.6 s after its
  // 3.4 m ride down: a door closing (+0.3 hPa, 2.5 m of apparent descent,
  // for 1 s) and one opening (-0.2 hPa for 1.5 s) in each wait, 0.1 hPa of
  // noise, the weather trend. The ride is still one descent of one floor,
  // its altitude change right, and no other move.
  const std::vector<sim::PressurePulse> doors = {
      {9.0, 1.0, 0.3}, {12.0, 1.5, -0.2}, {24.0, 1.0, 0.3}, {27.0, 1.5, -0.2}};
  for (bool gyro : {false, true}) {
    for (double rate_hz : {kDefaultBaroRate_hz, 50.0}) {
      for (uint64_t seed : kSeeds) {
        const Result r = run("lift_slow", gyro, seed, 0.0, rate_hz, doors);
        const auto m = moves(r);
        const std::string where = "gyro " + std::to_string(gyro) + " rate " + std::to_string(rate_hz) +
                                  " seed " + std::to_string(seed);
        ASSERT_FALSE(m.empty()) << where;
        for (const auto& mv : m) EXPECT_EQ(mv.first, VerticalState::kDescending) << where;
        EXPECT_EQ(m.back().second, VerticalVia::kElevator) << where;
        EXPECT_EQ(r.floors, -1) << where;
        EXPECT_NEAR(r.end_altitude_m - r.start_altitude_m, -3.4, kAltitudeTolerance_m) << where;
      }
    }
  }
}

TEST(VerticalSim, StillThroughWeatherDriftStaysLevel) {
  // Ten minutes on a table while the weather moves the pressure by 1 hPa/h
  // (8.5 m/h of apparent descent) and the barometer reads 0.1 hPa of noise.
  const Result r = run("still", true, 1, 600.0);
  EXPECT_TRUE(moves(r).empty()) << moves(r).size() << " false moves";
  EXPECT_EQ(r.floors, 0);
}

// ---------------------------------------------------------------------------
// Clips as other devices record them: cut out of a longer recording (the
// first sample already riding or climbing, the last one still moving or
// just stopped), barometers at 1 Hz and at 50 Hz, door transients, and the
// altitude change as the reference scorer reads it: the altitude_m of the
// last VERTICAL / FLOOR / END event in a stretch minus that of the first.

struct Clip {
  std::vector<Event> events;      ///< VERTICAL and FLOOR, in order
  std::vector<double> truth_t_s;  ///< every row: time and true altitude
  std::vector<double> truth_m;
  double end_t_s = 0.0;
  double end_altitude_m = 0.0;    ///< END's altitude_m (the fused altitude)
  VerticalState end_state = VerticalState::kLevel;
};

Clip run_clip(const std::string& scenario, sim::SimSettings s, bool gyro) {
  s.errors.baro_noise_hpa = kIssueBaroNoise_hpa;
  s.errors.baro_trend_hpa_per_h = kWeatherTrend_hpa_per_h;
  Pipeline p;
  VerticalMotion det;
  p.add_detector(&det);
  Clip c;
  auto drain = [&]() {
    Event e[8];
    size_t n;
    while ((n = p.poll(e, 8)) > 0) {
      for (size_t i = 0; i < n; ++i) {
        if (e[i].cls == EventClass::kVertical || e[i].cls == EventClass::kFloor) c.events.push_back(e[i]);
      }
    }
  };
  std::string error;
  const bool ok = sim::simulate(scenario, s, [&](const sim::SimFrame& f) {
    push_sim_frame(p, f, gyro);
    drain();
    c.truth_t_s.push_back(f.row.t_s);
    c.truth_m.push_back(f.true_altitude_m);
  }, &error);
  EXPECT_TRUE(ok) << error;
  p.finish();
  drain();
  c.end_t_s = c.truth_t_s.empty() ? 0.0 : c.truth_t_s.back();
  c.end_altitude_m = det.altitude_m();
  c.end_state = det.state();
  return c;
}

double event_altitude_m(const Event& e) {
  return e.cls == EventClass::kVertical ? e.vertical.altitude_m : e.floor.altitude_m;
}

double truth_at(const Clip& c, double t_s) {
  const auto it = std::lower_bound(c.truth_t_s.begin(), c.truth_t_s.end(), t_s);
  if (it == c.truth_t_s.end()) return c.truth_m.back();
  return c.truth_m[static_cast<size_t>(it - c.truth_t_s.begin())];
}

/// The scorer's reported change over the whole clip: the last event's
/// altitude (END's when the clip ends there) minus the first one's.
double reported_change_m(const Clip& c) {
  if (c.events.empty()) return 0.0;
  return c.end_altitude_m - event_altitude_m(c.events.front());
}

std::string trace(const Clip& c) {
  std::string out;
  for (const Event& e : c.events) {
    out += e.cls == EventClass::kFloor ? " F" : " V" + std::to_string(static_cast<int>(e.vertical.state));
    out += "@" + std::to_string(e.t_us * 1e-6) + ":" + std::to_string(event_altitude_m(e));
  }
  return out + " END:" + std::to_string(c.end_altitude_m);
}

std::vector<std::pair<VerticalState, VerticalVia>> clip_moves(const Clip& c) {
  std::vector<std::pair<VerticalState, VerticalVia>> out;
  for (const Event& e : c.events) {
    if (e.cls == EventClass::kVertical && e.vertical.state != VerticalState::kLevel)
      out.emplace_back(e.vertical.state, e.vertical.via);
  }
  return out;
}

int clip_floors(const Clip& c) {
  int n = 0;
  for (const Event& e : c.events) n += e.cls == EventClass::kFloor ? e.floor.delta : 0;
  return n;
}

/// Altitude tolerance at a clip's edges, m: 0.1 hPa of noise per reading
/// (0.85 m), and only the few seconds of a moving device's readings at the
/// edge to place the start (a line through them) or the end (the filter,
/// which overshoots a fast stop a little) with.
constexpr double kClipAltitudeTolerance_m = 1.0;

struct ClipCase {
  const char* name;
  const char* scenario;
  double start_s, duration_s;  ///< the cut (0: none)
  double from_s;               ///< clip time the move starts from: its onset, or 0 when cut mid-move
  VerticalState state;
  VerticalVia via;
  bool ends_moving;            ///< the clip ends before the move does
};

class VerticalClip : public ::testing::TestWithParam<std::tuple<ClipCase, bool>> {};

TEST_P(VerticalClip, OneMoveRightAltitudesNoFalseFloor) {
  const ClipCase k = std::get<0>(GetParam());
  const bool gyro = std::get<1>(GetParam());
  for (uint64_t seed : kSeeds) {
    sim::SimSettings s;
    s.seed = seed;
    s.start_s = k.start_s;
    s.duration_s = k.duration_s;
    const Clip c = run_clip(k.scenario, s, gyro);
    const std::string where = std::string(k.scenario) + " seed " + std::to_string(seed) + " gyro " +
                              std::to_string(gyro) + trace(c);
    const auto m = clip_moves(c);
    ASSERT_FALSE(m.empty()) << where;
    for (const auto& mv : m) EXPECT_EQ(mv.first, k.state) << where;
    EXPECT_EQ(m.back().second, k.via) << where;
    // The first event is the move, at the altitude it started from (the
    // clip's first when it starts mid-move).
    const Event& first = c.events.front();
    ASSERT_EQ(first.cls, EventClass::kVertical) << where;
    const double from_m = truth_at(c, k.from_s);
    EXPECT_NEAR(first.vertical.altitude_m, from_m, kClipAltitudeTolerance_m) << where;
    // END carries the altitude at the end, moving or not.
    EXPECT_NEAR(c.end_altitude_m, c.truth_m.back(), kClipAltitudeTolerance_m) << where;
    EXPECT_EQ(c.end_state != VerticalState::kLevel, k.ends_moving) << where;
    // Floors follow the reported altitude: never more than it climbed.
    const double change_m = reported_change_m(c);
    const double true_change_m = c.truth_m.back() - from_m;
    EXPECT_NEAR(change_m, true_change_m, kClipAltitudeTolerance_m) << where;
    EXPECT_LE(std::abs(clip_floors(c)) * 3.0, std::abs(true_change_m) + kClipAltitudeTolerance_m) << where;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cuts, VerticalClip,
    ::testing::Combine(
        ::testing::Values(
            // lift_tall rides 13.8-29.4 s (2.5 m/s from 16.8 s): start 3 s into the ride,
            // end 4 s before its stop, or both
            ClipCase{"tall_from_mid", "lift_tall", 16.8, 0.0, 0.0, VerticalState::kAscending, VerticalVia::kElevator, false},
            ClipCase{"tall_to_mid", "lift_tall", 0.0, 25.4, 13.8, VerticalState::kAscending, VerticalVia::kElevator, true},
            ClipCase{"tall_mid_only", "lift_tall", 18.0, 8.0, 0.0, VerticalState::kAscending, VerticalVia::kElevator, true},

            // lift_medium rides 13.8-28.9 s down at 1 m/s
            ClipCase{"medium_from_mid", "lift_medium", 18.0, 0.0, 0.0, VerticalState::kDescending, VerticalVia::kElevator, false},
            ClipCase{"medium_to_mid", "lift_medium", 0.0, 24.0, 13.8, VerticalState::kDescending, VerticalVia::kElevator, true}),
        ::testing::Bool()),
    [](const ::testing::TestParamInfo<VerticalClip::ParamType>& info) {
      return std::string(std::get<0>(info.param).name) + (std::get<1>(info.param) ? "_gyro" : "_accel_only");
    });

TEST(VerticalSim, FloorsCarryTheAltitudeOfTheirTime) {
  // Every FLOOR of the lift scenarios, with and without a gyroscope, every
  // seed, at 25 and 50 Hz: its altitude_m is where the device was at its t
  // (less the weather trend's apparent descent by then, which no detector
  // can tell from a move). The filter's altitude, which they carried before,
  // coasts past a stop and lags a start without a gyroscope: up to 1.55 m
  // off at 25 Hz, 34 of 270 floors beyond 0.5 m (15 at 50 Hz). The readings
  // around the time the device passed the floor: 2 of 270 beyond 0.5 m
  // (0.54 m, the last floor of lift_tall seed 1 as it brakes;
  // docs/notes/vertical.md, "Out of sample"), none at 50 Hz.
  constexpr double kFloorAltitudeTolerance_m = 0.6;
  const float trend_m_per_hpa = pressure_altitude_m(1000.0f) - pressure_altitude_m(1001.0f);
  for (const char* scenario : {"lift_tall", "lift_medium", "lift_slow"}) {
    for (bool gyro : {false, true}) {
      for (double rate_hz : {kDefaultBaroRate_hz, 50.0}) {
        for (uint64_t seed : kSeeds) {
          sim::SimSettings s;
          s.seed = seed;
          s.baro_rate_hz = rate_hz;
          const Clip c = run_clip(scenario, s, gyro);
          int floors = 0;
          for (const Event& e : c.events) {
            if (e.cls != EventClass::kFloor) continue;
            ++floors;
            const double t_s = e.t_us * 1e-6;
            const double trend_m = trend_m_per_hpa * kWeatherTrend_hpa_per_h * t_s / 3600.0;
            EXPECT_NEAR(e.floor.altitude_m + trend_m, truth_at(c, t_s), kFloorAltitudeTolerance_m)
                << scenario << " gyro " << gyro << " rate " << rate_hz << " seed " << seed << " t " << t_s;
          }
          EXPECT_GT(floors, 0) << scenario << " seed " << seed;
        }
      }
    }
  }
}

TEST(VerticalClip, StairsCutMidFlightClimbAndEndRight) {
  // stairs_up climbs 8.3-40.8 s in 4 flights with landings: a clip from the
  // second flight on, and one that ends on the third. The climb is slow
  // (0.27 m/s on a flight, level on a landing), so its onset inside the clip
  // may come a flight late; what must hold: only ascents, on stairs, END at
  // the right altitude and no floor the clip did not climb.
  struct Cut { double start_s, duration_s; };
  for (const Cut cut : {Cut{18.0, 0.0}, Cut{0.0, 30.0}}) {
    for (bool gyro : {false, true}) {
      for (uint64_t seed : kSeeds) {
        sim::SimSettings s;
        s.seed = seed;
        s.start_s = cut.start_s;
        s.duration_s = cut.duration_s;
        const Clip c = run_clip("stairs_up", s, gyro);
        const std::string where = "start " + std::to_string(cut.start_s) + " seed " + std::to_string(seed) +
                                  " gyro " + std::to_string(gyro) + trace(c);
        const auto m = clip_moves(c);
        ASSERT_FALSE(m.empty()) << where;
        for (const auto& mv : m) EXPECT_EQ(mv.first, VerticalState::kAscending) << where;
        EXPECT_EQ(m.back().second, VerticalVia::kStairs) << where;
        EXPECT_NEAR(c.end_altitude_m, c.truth_m.back(), kClipAltitudeTolerance_m) << where;
        EXPECT_GE(clip_floors(c), 0) << where;
        EXPECT_LE(clip_floors(c) * 3.0, c.truth_m.back() - c.truth_m.front() + kClipAltitudeTolerance_m) << where;
      }
    }
  }
}

}  // namespace
}  // namespace kinema
