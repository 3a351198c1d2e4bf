// VerticalMotion on synthetic streams: a smooth lift ride and a stair climb
// (steps) give ascending/descending with the right means, floors per 3 m,
// and level again; barometer noise and held (repeated) values raise no alarm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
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

TEST(VerticalMotion, VerticalEventsStayInTimeOrderAcrossAStreamEnd) {
  // pipeline_fuzz's stream (after a reset of the engine): a 2 Hz IMU, a
  // reading 110 hPa off between level ones, the readings ~28 m up, the
  // stream ends (the pipeline's finish(): the detectors' on_end) and goes on
  // with the readings back at the level. The descent was dated at an onset
  // before the level the climb had ended in.
  struct Row {
    char kind;  // 'i' IMU, 'b' barometer (pressure in the first value), 'f' finish()
    int64_t t_us;
    Vec3 a, g;
    bool has_gyro;
  };
  const Row rows[] = {
      {'i', 0, {-0.02f, 5.68f, 7.97f}, {-0.0025f, 0.005f, -0.01f}, true},
      {'i', 500000, {-0.03f, 5.7f, 7.98f}, {-0.005f, 0.005f, -0.01f}, true},
      {'i', 1000000, {-0.04f, 5.69f, 7.97f}, {-0.0025f, 0.0025f, -0.0075f}, true},
      {'b', 1000001, {999.37f, 0.0f, 0.0f}, {}, false},
      {'i', 1500001, {-0.04f, 5.69f, 7.94f}, {-0.0025f, 0.005f, -0.005f}, true},
      {'i', 2000001, {0.02f, 5.67f, 7.98f}, {-0.0025f, 0.005f, -0.0075f}, true},
      {'i', 2500001, {-0.01f, 5.65f, 8.0f}, {-0.0025f, 0.0025f, -0.0125f}, true},
      {'i', 3000001, {0.0f, 5.66f, 7.98f}, {1.275f, 62.08f, 0.56f}, true},
      {'i', 3400001, {87.38f, 5.65f, 7.98f}, {-0.005f, 0.005f, -0.005f}, true},
      {'i', 3900001, {0.0f, 5.7f, 7.98f}, {0.0f, 0.0075f, -0.0075f}, true},
      {'b', 3900002, {999.24f, 0.0f, 0.0f}, {}, false},
      {'i', 4400002, {-0.01f, 5.7f, 7.97f}, {-0.0025f, 0.005f, -0.0075f}, true},
      {'i', 4900002, {-0.02f, 5.67f, 7.97f}, {-0.0025f, 0.0025f, -0.0075f}, true},
      {'i', 5400002, {-0.05f, 5.68f, 7.98f}, {-0.0025f, 0.005f, -0.005f}, true},
      {'i', 5900002, {-0.01f, 5.66f, 7.98f}, {-0.005f, 0.005f, -0.0075f}, true},
      {'i', 6400002, {0.01f, 5.72f, 8.0f}, {0.0f, 0.0025f, -0.005f}, true},
      {'b', 6400003, {999.38f, 0.0f, 0.0f}, {}, false},
      {'i', 6900003, {0.02f, 5.68f, 8.0f}, {-0.0025f, 0.005f, -0.005f}, true},
      {'i', 7400003, {-0.02f, 5.69f, 7.99f}, {-0.0025f, 0.0025f, -0.0075f}, true},
      {'i', 7900003, {0.0f, 5.68f, 7.95f}, {-0.0025f, 0.005f, -0.0075f}, true},
      {'i', 8400003, {0.03f, 5.69f, 7.94f}, {-0.01f, 0.0f, -0.0075f}, true},
      {'b', 8800003, {890.37f, 0.0f, 0.0f}, {}, false},
      {'b', 9200003, {995.99f, 0.0f, 0.0f}, {}, false},
      {'i', 9700003, {0.03f, 5.69f, 7.94f}, {-0.01f, 0.0f, -0.0075f}, true},
      {'f', 0, {}, {}, false},
      {'i', 10200003, {-0.06f, 0.04f, 9.75f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 10700003, {-0.1f, 0.03f, 9.74f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 11200003, {-0.09f, 0.04f, 9.78f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 11700003, {-0.07f, 0.03f, 9.74f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 12200003, {-0.07f, 0.02f, 9.76f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 12700003, {-0.09f, -0.01f, 9.76f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 13200003, {-0.09f, 0.05f, 9.77f}, {0.0f, 0.0f, 0.0f}, false},
      {'b', 13200004, {999.97f, 0.0f, 0.0f}, {}, false},
      {'i', 13700004, {-0.09f, 0.04f, 9.77f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 14200004, {-0.09f, 0.07f, 9.75f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 14700004, {-0.08f, 0.04f, 9.72f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 15200004, {-0.07f, 0.06f, 9.74f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 15700004, {-0.09f, 0.03f, 9.79f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 16200004, {-0.05f, 0.03f, 9.8f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 16700004, {-0.08f, 0.04f, 9.75f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 17200004, {-0.11f, 0.04f, 9.75f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 17700004, {-0.06f, 0.05f, 9.77f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 18200004, {-0.1f, 0.03f, 9.77f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 18700004, {-0.09f, 0.05f, 9.77f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 19200004, {-0.07f, 0.04f, 9.74f}, {0.0f, 0.0f, 0.0f}, false},
      {'i', 19700004, {-0.06f, 0.01f, 9.75f}, {0.0f, 0.0f, 0.0f}, false},
      {'b', 19700005, {999.95f, 0.0f, 0.0f}, {}, false},
      {'i', 20200005, {-0.1f, 0.05f, 9.74f}, {0.0f, 0.0f, 0.0f}, false},
  };
  Pipeline p;
  VerticalMotion d;
  p.add_detector(&d);
  Collect sink;
  p.set_callback([](const Event& e, void* c) { static_cast<Collect*>(c)->emit(e); }, &sink);
  for (const Row& r : rows) {
    if (r.kind == 'f') {
      p.finish();
    } else if (r.kind == 'b') {
      p.push_baro(BaroSample{r.t_us, r.a.x});
    } else {
      ImuSample s;
      s.t_us = r.t_us;
      s.accel_mps2 = r.a;
      s.gyro_rps = r.g;
      s.has_gyro = r.has_gyro;
      p.push_imu(s);
    }
  }
  int64_t last_us = INT64_MIN;
  int vertical = 0;
  for (const Event& e : sink.events) {
    if (e.cls != EventClass::kVertical) continue;
    ++vertical;
    EXPECT_GE(e.t_us, last_us) << "VERTICAL " << vertical;
    last_us = e.t_us;
  }
  EXPECT_GE(vertical, 2);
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
