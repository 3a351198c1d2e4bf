// VerticalMotion on synthetic streams: a smooth lift ride and a stair climb
// (steps) give ascending/descending with the right means, floors per 3 m,
// and level again; barometer noise and held (repeated) values raise no alarm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "engine/altitude.hpp"
#include "engine/pipeline.hpp"
#include "features/vertical_motion.hpp"

namespace kinema {
namespace {

constexpr float kImuRate_hz = 50.0f;
constexpr float kBaroRate_hz = 10.0f;
constexpr float kG = 9.81f;
constexpr float kPi = 3.14159265f;
constexpr float kP0_hpa = 1000.0f;

struct Collect final : EventSink {
  std::vector<Event> events;
  void emit(const Event& e) override { events.push_back(e); }
};

/// Altitude profile: level for `wait_s`, then `rise_m` at `speed_mps`, then
/// level; `steps` adds a 2 Hz step bounce of 3 m/s^2 while moving.
struct Profile {
  float wait_s = 20.0f, rise_m = 9.0f, speed_mps = 1.0f;
  bool steps = false;
  /// A landing: after pause_after_s of moving, level for pause_s.
  float pause_after_s = 1e9f, pause_s = 0.0f;
  /// Seconds spent moving by time t.
  float moved_s(float t) const {
    const float u = std::fmax(t - wait_s, 0.0f);
    return u <= pause_after_s ? u : std::fmax(pause_after_s, u - pause_s);
  }
  float height(float t) const {
    const float moving_s = std::fabs(rise_m) / speed_mps;
    return (rise_m > 0 ? 1.0f : -1.0f) * std::fmin(moved_s(t), moving_s) * speed_mps;
  }
  bool moving(float t) const {
    const float u = t - wait_s;
    const bool landing = u > pause_after_s && u < pause_after_s + pause_s;
    return u > 0.0f && !landing && moved_s(t) < std::fabs(rise_m) / speed_mps;
  }
};

/// A ride of rise_m at speed_mps from wait_s.
Profile ride(float wait_s, float rise_m, float speed_mps) {
  Profile p;
  p.wait_s = wait_s;
  p.rise_m = rise_m;
  p.speed_mps = speed_mps;
  return p;
}

/// The stream's first sample is at t0_us (a recording's time base may start anywhere, 0 too).
std::vector<Event> run(VerticalMotion& d, const Profile& prof, float seconds, float noise_hpa, uint32_t seed = 1,
                       int64_t t0_us = 0, float baro_rate_hz = kBaroRate_hz) {
  Collect sink;
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  ImuSample s;
  s.has_gyro = false;
  ImuFrame f;
  f.sample = &s;
  f.dt_s = 1.0f / kImuRate_hz;
  const int n = static_cast<int>(seconds * kImuRate_hz);
  const int per_baro = static_cast<int>(kImuRate_hz / baro_rate_hz);
  float held_hpa = 0.0f;
  for (int i = 0; i < n; ++i) {
    const float t = static_cast<float>(i) / kImuRate_hz;
    s.t_us = t0_us + static_cast<int64_t>(i) * 20000;
    const float bounce = prof.steps && prof.moving(t) ? 3.0f * std::sin(2.0f * kPi * 2.0f * t) : 0.0f;
    s.accel_mps2 = Vec3{0.0f, 0.0f, kG + bounce};
    d.on_imu(f, sink);
    // A new pressure every per_baro samples, the held value in between (as
    // loggers write it into every row).
    if (i % per_baro == 0) {
      const float h = prof.height(t);
      held_hpa = kP0_hpa * std::pow(1.0f - h / 44330.8f, 5.25588f) + noise_hpa * noise(rng);
    }
    BaroSample b{s.t_us, held_hpa};
    d.on_baro(b, pressure_altitude_m(held_hpa), sink);
  }
  return sink.events;
}

int count(const std::vector<Event>& ev, EventClass c) {
  int n = 0;
  for (const Event& e : ev) n += e.cls == c;
  return n;
}

/// The ascending/descending events, each expected to be `state` by `via`.
int count_moves(const std::vector<Event>& ev, VerticalState state, VerticalVia via) {
  int n = 0;
  for (const Event& e : ev) {
    if (e.cls != EventClass::kVertical || e.vertical.state == VerticalState::kLevel) continue;
    EXPECT_EQ(e.vertical.state, state);
    EXPECT_EQ(e.vertical.via, via);
    ++n;
  }
  return n;
}

TEST(VerticalMotion, LiftRideUp) {
  VerticalMotion d;
  Profile p;  // 9 m at 1 m/s
  const auto ev = run(d, p, 60.0f, 0.03f);
  ASSERT_GE(count(ev, EventClass::kVertical), 2);
  const Event& up = ev.front();
  EXPECT_EQ(up.cls, EventClass::kVertical);
  EXPECT_EQ(up.vertical.state, VerticalState::kAscending);
  EXPECT_EQ(up.vertical.via, VerticalVia::kElevator);
  EXPECT_NEAR(up.t_us * 1e-6, 20.0, 3.0);
  EXPECT_EQ(count(ev, EventClass::kFloor), 3);
  EXPECT_EQ(d.state(), VerticalState::kLevel);
  EXPECT_EQ(d.floors(), 3);
  EXPECT_NEAR(d.altitude_m() - pressure_altitude_m(kP0_hpa), 9.0f, 0.5f);
}

TEST(VerticalMotion, FloorsCarryTheAltitudeOfTheirTime) {
  // 12 m down at 1 m/s without a gyroscope (the filter, assuming no
  // acceleration, lags the start and coasts past the stop by most of a
  // metre): every FLOOR is where the ride was at its t, from the readings
  // around the time the device passed the floor, and lies inside the ride.
  VerticalMotion d;
  const Profile p = ride(20.0f, -12.0f, 1.0f);
  const auto ev = run(d, p, 60.0f, 0.0f);
  const float base_m = pressure_altitude_m(kP0_hpa);
  ASSERT_EQ(count(ev, EventClass::kFloor), 4);
  for (const Event& e : ev) {
    if (e.cls != EventClass::kFloor) continue;
    const float t_s = static_cast<float>(e.t_us) * 1e-6f;
    EXPECT_NEAR(e.floor.altitude_m - base_m, p.height(t_s), 0.1f) << "t " << t_s;
    EXPECT_GE(t_s, p.wait_s);
    EXPECT_LE(e.t_us, e.t_emit_us);
  }
}

TEST(VerticalMotion, StairsDown) {
  VerticalMotion d;
  Profile p;
  p.rise_m = -7.0f;  // two floors and a bit
  p.speed_mps = 0.25f;
  p.steps = true;
  const auto ev = run(d, p, 70.0f, 0.03f);
  bool found = false;
  for (const Event& e : ev) {
    if (e.cls == EventClass::kVertical && e.vertical.state == VerticalState::kDescending) {
      EXPECT_EQ(e.vertical.via, VerticalVia::kStairs);
      found = true;
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(d.floors(), -2);
}

TEST(VerticalMotion, NoiseAndHeldValuesRaiseNoAlarm) {
  // Ten minutes level with 0.1 hPa of noise (about 0.85 m), five seeds.
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    VerticalMotion d;
    Profile p;
    p.rise_m = 0.0f;
    p.wait_s = 1e9f;
    const auto ev = run(d, p, 600.0f, 0.1f, seed);
    EXPECT_EQ(count(ev, EventClass::kVertical), 0) << "seed " << seed;
  }
}

TEST(VerticalMotion, StreamEndingAfterAStopClosesTheMove) {
  // 9 m up at 1 m/s from 20 s, stopped at 29 s; the stream ends at 35 s,
  // once the speed has fallen below level_speed_mps (without a gyroscope
  // the filter takes a few seconds to see the stop) but before level_hold_s
  // of it: the end closes the move, at the altitude it stopped at.
  VerticalMotion d;
  Profile p;
  const auto ev = run(d, p, 35.0f, 0.03f);
  for (const Event& e : ev) EXPECT_NE(e.cls == EventClass::kVertical ? e.vertical.state : VerticalState::kAscending,
                                      VerticalState::kLevel);
  Collect end;
  d.on_end(static_cast<int64_t>(35.0f * 1e6f), end);
  ASSERT_EQ(end.events.size(), 1u);
  EXPECT_EQ(end.events[0].cls, EventClass::kVertical);
  EXPECT_EQ(end.events[0].vertical.state, VerticalState::kLevel);
  EXPECT_NEAR(end.events[0].vertical.altitude_m - pressure_altitude_m(kP0_hpa), 9.0f, 0.5f);
  EXPECT_EQ(d.state(), VerticalState::kLevel);
}

TEST(VerticalMotion, StreamEndingMidRideStaysMoving) {
  // The same ride cut at 25 s, half way: no level event, still ascending.
  VerticalMotion d;
  Profile p;
  run(d, p, 25.0f, 0.03f);
  Collect end;
  d.on_end(static_cast<int64_t>(25.0f * 1e6f), end);
  EXPECT_TRUE(end.events.empty());
  EXPECT_EQ(d.state(), VerticalState::kAscending);
  EXPECT_NEAR(d.altitude_m() - pressure_altitude_m(kP0_hpa), 5.0f, 0.5f);
}

TEST(VerticalMotion, RideUnderWayAtTheFirstReadingStartsThere) {
  // The first reading is already 3 s into a 1 m/s ride (a clip cut from a
  // longer recording): the move is reported from the first sample, at the
  // altitude it had then.
  VerticalMotion d;
  const auto ev = run(d, ride(-3.0f, 12.0f, 1.0f), 30.0f, 0.03f);
  ASSERT_FALSE(ev.empty());
  const Event& up = ev.front();
  ASSERT_EQ(up.cls, EventClass::kVertical);
  EXPECT_EQ(up.vertical.state, VerticalState::kAscending);
  EXPECT_EQ(up.t_us, 0);
  EXPECT_NEAR(up.vertical.altitude_m - pressure_altitude_m(kP0_hpa), 3.0f, 0.3f);
}

TEST(VerticalMotion, SlowLiftDown) {
  // An old lift: 7 m down at 0.25 m/s, smooth. One descent by lift, two
  // (3 m) floors, level again at the right altitude.
  VerticalMotion d;
  const auto ev = run(d, ride(20.0f, -7.0f, 0.25f), 70.0f, 0.03f);
  EXPECT_EQ(count_moves(ev, VerticalState::kDescending, VerticalVia::kElevator), 1);
  EXPECT_EQ(d.floors(), -2);
  EXPECT_EQ(d.state(), VerticalState::kLevel);
  EXPECT_NEAR(d.altitude_m() - pressure_altitude_m(kP0_hpa), -7.0f, 0.5f);
}

TEST(VerticalMotion, LongLandingKeepsCountingFloors) {
  // Stairs up 9 m at 0.3 m/s with a 10 s rest on a landing half way: only
  // ascents on stairs, and the floors go on counting from where they were
  // (three in all, not two plus a fresh count).
  VerticalMotion d;
  Profile p = ride(20.0f, 9.0f, 0.3f);
  p.steps = true;
  p.pause_after_s = 15.0f;
  p.pause_s = 10.0f;
  const auto ev = run(d, p, 90.0f, 0.03f);
  EXPECT_GE(count_moves(ev, VerticalState::kAscending, VerticalVia::kStairs), 1);
  EXPECT_EQ(d.floors(), 3);
  EXPECT_EQ(d.state(), VerticalState::kLevel);
  EXPECT_NEAR(d.altitude_m() - pressure_altitude_m(kP0_hpa), 9.0f, 0.5f);
}

TEST(VerticalMotion, FirstReadingAtTimeZeroCounts) {
  // The same stream with its first barometer reading at t = 0 and with its
  // time base 1 s later: a reading at t = 0 is a reading like any other
  // (no time stamp means "none yet"), so the events are the same, shifted.
  // A ride 5 s in, with 0.1 hPa of noise, so that the first readings still
  // weigh in the level it starts from.
  constexpr int64_t kShift_us = 1000000;
  const Profile p = ride(5.0f, 9.0f, 1.0f);
  VerticalMotion at_zero, later;
  const auto a = run(at_zero, p, 30.0f, 0.1f, 7, 0);
  const auto b = run(later, p, 30.0f, 0.1f, 7, kShift_us);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(count(a, EventClass::kVertical), 2);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].cls, b[i].cls) << i;
    EXPECT_EQ(a[i].t_us + kShift_us, b[i].t_us) << i;
    if (a[i].cls == EventClass::kVertical) {
      EXPECT_EQ(a[i].vertical.state, b[i].vertical.state) << i;
      // Bit for bit: every computation uses time differences only.
      EXPECT_EQ(a[i].vertical.altitude_m, b[i].vertical.altitude_m) << i;
    }
  }
}

TEST(VerticalMotion, ReadingsLeftBehindByAFastStartReanchorWithItsSpeed) {
  // No gyroscope (the filter allows a random acceleration of a tenth of
  // m/s^2) and a barometer read once a second: a tall building's lift
  // starting at 6 m/s from 20 s moves the readings metres past the filter's
  // gate, and after outlier_reset_s (the readings at 21, 22 and 23 s) they
  // re-anchor it. The filter then rides at about the lift's speed, not at
  // the one it had (else the next readings leave the gate again, and again);
  // the ride (49.5 m) is one ascent of 16 floors, level again at its altitude.
  const Profile lift = ride(20.0f, 49.5f, 6.0f);
  VerticalMotion riding;
  run(riding, lift, 25.5f, 0.1f, 1, 0, 1.0f);
  EXPECT_NEAR(riding.vertical_speed_mps(), 6.0f, 1.5f);
  VerticalMotion d;
  const auto ev = run(d, lift, 70.0f, 0.1f, 1, 0, 1.0f);
  EXPECT_EQ(count_moves(ev, VerticalState::kAscending, VerticalVia::kElevator), 1);
  EXPECT_EQ(d.floors(), 16);
  EXPECT_EQ(d.state(), VerticalState::kLevel);
  EXPECT_NEAR(d.altitude_m() - pressure_altitude_m(kP0_hpa), 49.5f, 1.0f);
}

/// The most FLOOR events that left with one sample (one t_emit).
int most_floors_per_sample(const std::vector<Event>& ev) {
  int most = 0, run = 0;
  int64_t t_emit_us = 0;
  for (const Event& e : ev) {
    if (e.cls != EventClass::kFloor) continue;
    run = run > 0 && e.t_emit_us == t_emit_us ? run + 1 : 1;
    t_emit_us = e.t_emit_us;
    most = std::max(most, run);
  }
  return most;
}

int floor_sum(const std::vector<Event>& ev) {
  int sum = 0;
  for (const Event& e : ev) sum += e.cls == EventClass::kFloor ? e.floor.delta : 0;
  return sum;
}

TEST(VerticalMotion, PressureStepOfAMountainGivesBoundedFloorEvents) {
  // pipeline_fuzz: the readings step by 100 hPa (850 m) and stay. The
  // filter re-anchors after outlier_reset_s; the floors of that change came
  // out of one sample, hundreds of events at once.
  for (const float rise_m : {850.0f, -850.0f, 40.0f}) {
    SCOPED_TRACE(rise_m);
    VerticalMotion d;
    const auto ev = run(d, ride(10.0f, rise_m, 1e4f), 60.0f, 0.03f);
    // (run() gives the IMU and the barometer sample of a stamp the same t:
    // two calls)
    EXPECT_LE(most_floors_per_sample(ev), 2 * d.settings().max_floor_events_per_sample);
    EXPECT_EQ(floor_sum(ev), d.floors());
  }
}

/// Replays a pipeline_fuzz trace (tests/data/fuzz_*_trace.txt: the lines
/// PIPELINE_FUZZ_TRACE=1 prints, "imu t T a X Y Z g X Y Z m X Y Z gyro G mag M",
/// "baro t T p P", "finish") through a pipeline with a VerticalMotion; returns
/// the events.
std::vector<Event> replay_trace(const char* name, float imu_rate_hz, VerticalMotion& d) {
  PipelineSettings settings;
  settings.imu_rate_hz = imu_rate_hz;
  settings.attitude.use_magnetometer = false;
  Pipeline p(settings);
  p.add_detector(&d);
  Collect sink;
  p.set_callback([](const Event& e, void* c) { static_cast<Collect*>(c)->emit(e); }, &sink);
  const std::string path = std::string(KINEMA_SOURCE_DIR) + "/tests/data/" + name;
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::string line;
  while (std::getline(in, line)) {
    long long t_us = 0;
    ImuSample s;
    int gyro = 0, mag = 0;
    float pressure_hpa = 0.0f;
    if (std::sscanf(line.c_str(), "imu t %lld a %f %f %f g %f %f %f m %f %f %f gyro %d mag %d", &t_us,
                    &s.accel_mps2.x, &s.accel_mps2.y, &s.accel_mps2.z, &s.gyro_rps.x, &s.gyro_rps.y, &s.gyro_rps.z,
                    &s.mag_ut.x, &s.mag_ut.y, &s.mag_ut.z, &gyro, &mag) == 12) {
      s.t_us = t_us;
      s.has_gyro = gyro != 0;
      s.has_mag = mag != 0;
      p.push_imu(s);
    } else if (std::sscanf(line.c_str(), "baro t %lld p %f", &t_us, &pressure_hpa) == 2) {
      p.push_baro(BaroSample{t_us, pressure_hpa});
    } else if (line == "finish") {
      p.finish();
    }
  }
  return sink.events;
}

/// Whether the events of class cls come in time order (and how many).
int in_time_order(const std::vector<Event>& ev, EventClass cls) {
  int64_t last_us = INT64_MIN;
  int n = 0;
  for (const Event& e : ev) {
    if (e.cls != cls) continue;
    ++n;
    EXPECT_GE(e.t_us, last_us) << event_class_name(cls) << " " << n;
    last_us = e.t_us;
  }
  return n;
}

TEST(VerticalMotion, VerticalEventsStayInTimeOrderAcrossAStreamEnd) {
  // pipeline_fuzz: a 2 Hz IMU, a reading 110 hPa off between level ones, the
  // readings ~28 m up, the stream ends (the detectors' on_end) and goes on
  // with the readings back at the level. The level was dated where the
  // readings last went on, before a change of means reported since.
  VerticalMotion d;
  const std::vector<Event> ev = replay_trace("fuzz_vertical_order_trace.txt", 0.0f, d);
  EXPECT_GE(in_time_order(ev, EventClass::kVertical), 3);
}

TEST(VerticalMotion, FloorEventsStayInTimeOrder) {
  // pipeline_fuzz: readings that jump about (25 Hz IMU); a floor counted at
  // a stop, on its mean, was dated before one counted on the way.
  VerticalMotion d;
  const std::vector<Event> ev = replay_trace("fuzz_floor_order_trace.txt", 25.0f, d);
  EXPECT_GE(in_time_order(ev, EventClass::kFloor), 2);
  EXPECT_EQ(floor_sum(ev), d.floors());
}

TEST(VerticalMotion, AFirstReadingOffByItsNoiseIsNoMove) {
  // Level throughout, 25 readings a second, but the first reading 1.5 m
  // high (0.18 hPa: two standard deviations of 0.1 hPa of noise, one
  // recording in twenty). The filter's speed, free at the start (a clip may
  // start in a riding lift), swings down as the next readings come lower;
  // the level the smoothed speed's candidate starts from must be the
  // readings' mean by then, not that first reading, or the 1.5 m read as a
  // descent from the first sample.
  VerticalMotion d;
  Collect sink;
  ImuSample s;
  s.has_gyro = false;
  s.accel_mps2 = Vec3{0.0f, 0.0f, kG};
  ImuFrame f;
  f.sample = &s;
  f.dt_s = 1.0f / kImuRate_hz;
  constexpr float kFirstHigh_m = 1.5f;
  const float level_hpa = kP0_hpa;
  const float first_hpa = kP0_hpa * std::pow(1.0f - kFirstHigh_m / 44330.8f, 5.25588f);
  for (int i = 0; i < static_cast<int>(30.0f * kImuRate_hz); ++i) {
    s.t_us = static_cast<int64_t>(i) * 20000;
    d.on_imu(f, sink);
    // A reading every other sample, each one new (25 Hz).
    const float hpa = (i == 0 ? first_hpa : level_hpa) + (i % 4 == 2 ? 0.001f : 0.0f);
    if (i % 2 == 0) d.on_baro(BaroSample{s.t_us, hpa}, pressure_altitude_m(hpa), sink);
  }
  d.on_end(s.t_us, sink);
  EXPECT_EQ(count(sink.events, EventClass::kVertical), 0);
  EXPECT_EQ(d.floors(), 0);
}

TEST(VerticalMotion, StateIsSmall) { EXPECT_LT(sizeof(VerticalMotion), 2048u); }

}  // namespace
}  // namespace kinema
