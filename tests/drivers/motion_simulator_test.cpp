// Tests of drivers/sim: the truth is self-consistent, the sensors read what
// the truth implies, the error model does what its settings say, and the
// documented scenario profiles hold.
#include "drivers/sim/motion_simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "drivers/log/labelled_log.hpp"
#include "engine/quaternion.hpp"

namespace kinema::sim {
namespace {

constexpr double kG = 9.80665;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kUsPerS = 1e6;

std::vector<SimFrame> run(const std::string& scenario, const SimSettings& settings) {
  std::vector<SimFrame> frames;
  std::string error;
  EXPECT_TRUE(simulate(scenario, settings, [&](const SimFrame& f) { frames.push_back(f); }, &error))
      << error;
  return frames;
}

/// Angle between two attitudes in degrees, computed in double: float acos
/// near 1 cannot resolve angles below ~0.04 deg.
double angle_deg(const Quat& a, const Quat& b) {
  const Quat d = a.conjugate() * b;
  const double v = std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z);
  return 2.0 * std::atan2(v, std::fabs(double(d.w))) * kRadToDeg;
}

SimSettings ideal() {
  SimSettings s;
  s.ideal = true;
  return s;
}

Vec3 world_field(const EarthModel& e) {
  const double dip = e.mag_dip_deg * 3.14159265358979323846 / 180.0;
  return Vec3{0.0f, static_cast<float>(e.mag_field_ut * std::cos(dip)),
              static_cast<float>(-e.mag_field_ut * std::sin(dip))};
}

TEST(MotionSimulator, ScenarioTable) {
  const std::vector<std::string> expected = {"still", "rotate_x", "rotate_y", "rotate_z",
                                             "walk_pocket", "shake", "lift", "stairs_up",
                                             "stairs_down", "lift_tall", "lift_slow",
                                             "lift_medium", "stairs_up_fast"};
  EXPECT_EQ(scenario_names(), expected);
  for (const std::string& name : expected) {
    ScenarioInfo info;
    ASSERT_TRUE(scenario_info(name, &info)) << name;
    EXPECT_EQ(info.name, name);
    EXPECT_GT(info.duration_s, 0.0);
    EXPECT_FALSE(info.description.empty());
  }
  EXPECT_FALSE(scenario_info("nope", nullptr));
}

TEST(MotionSimulator, RejectsBadSettings) {
  MotionSimulator sim;
  std::string error;
  EXPECT_FALSE(sim.init("dance", SimSettings{}, &error));
  EXPECT_NE(error.find("dance"), std::string::npos);
  SimSettings s;
  s.imu_rate_hz = 0.0;
  EXPECT_FALSE(sim.init("still", s, &error));
  s = SimSettings{};
  s.baro_rate_hz = -1.0;
  EXPECT_FALSE(sim.init("still", s, &error));
  s = SimSettings{};
  s.duration_s = -1.0;
  EXPECT_FALSE(sim.init("still", s, &error));
  s = SimSettings{};
  s.errors.time_jitter_fraction = 0.5;
  EXPECT_FALSE(sim.init("still", s, &error));
  SimFrame f;
  EXPECT_FALSE(sim.next(f));
}

TEST(MotionSimulator, IdealStillReadsGravityAndField) {
  const SimSettings s = ideal();
  const std::vector<SimFrame> frames = run("still", s);
  ASSERT_FALSE(frames.empty());
  const Quat q0 = frames.front().row.true_q;
  const Vec3 field = world_field(s.earth);
  int imu = 0;
  for (const SimFrame& f : frames) {
    EXPECT_EQ(f.row.label, "still");
    EXPECT_EQ(f.row.true_moving, 0);
    if (!f.imu) continue;
    ++imu;
    EXPECT_NEAR(f.row.accel_mps2.x, 0.0, 1e-4);
    EXPECT_NEAR(f.row.accel_mps2.y, 0.0, 1e-4);
    EXPECT_NEAR(f.row.accel_mps2.z, kG, 1e-4);
    EXPECT_NEAR(f.row.gyro_rps.norm(), 0.0, 1e-6);
    const Vec3 expected_mag = q0.rotate_inverse(field);
    ASSERT_TRUE(f.row.has_mag);
    EXPECT_NEAR(f.row.mag_ut.x, expected_mag.x, 1e-3);
    EXPECT_NEAR(f.row.mag_ut.y, expected_mag.y, 1e-3);
    EXPECT_NEAR(f.row.mag_ut.z, expected_mag.z, 1e-3);
    EXPECT_EQ(f.row.true_q.w, q0.w);
    EXPECT_EQ(f.row.true_q.z, q0.z);
  }
  EXPECT_EQ(imu, 6000);  // 60 s at 100 Hz
  // Lying flat: the attitude is a pure heading, 25 deg about Up.
  EXPECT_NEAR(2.0 * std::atan2(q0.z, q0.w) * kRadToDeg, 25.0, 1e-3);
}

class IdealRotation : public ::testing::TestWithParam<int> {};

TEST_P(IdealRotation, GyroIntegratesToTruthAndDocumentedAngle) {
  const int axis = GetParam();
  const std::string name = std::string("rotate_") + "xyz"[axis];
  const std::vector<SimFrame> frames = run(name, ideal());
  Quat q = frames.front().row.true_q;
  double angle_rad = 0.0, off_axis_max = 0.0, rate_max = 0.0;
  const SimFrame* prev = nullptr;
  for (const SimFrame& f : frames) {
    if (!f.imu) continue;
    if (prev) {
      // q <- q (x) exp(w dt / 2), the gyro of the earlier sample held over dt.
      const double dt = (f.row.t_s - prev->row.t_s);
      q = (q * Quat::from_rotation_vector(prev->row.gyro_rps * static_cast<float>(dt))).normalized();
      angle_rad += prev->row.gyro_rps[axis] * dt;
    }
    for (int k = 0; k < 3; ++k)
      if (k != axis) off_axis_max = std::max(off_axis_max, std::fabs(double(f.row.gyro_rps[k])));
    rate_max = std::max(rate_max, double(f.row.gyro_rps[axis]));
    // The simulator's gyro is the exact body rate of the truth.
    EXPECT_NEAR((f.row.gyro_rps - f.true_gyro_rps).norm(), 0.0, 1e-5);
    prev = &f;
  }
  const Quat q_end = prev->row.true_q;
  EXPECT_LT(angle_deg(q, q_end), 0.1);
  EXPECT_NEAR(angle_rad * kRadToDeg, 450.0, 0.1);   // documented: 1.25 turns
  EXPECT_NEAR(rate_max * kRadToDeg, 90.0, 0.01);    // documented cruise rate
  EXPECT_LT(off_axis_max, 1e-4);
  // Documented final attitude: 90 deg about the device axis.
  const Vec3 a{axis == 0 ? 1.0f : 0.0f, axis == 1 ? 1.0f : 0.0f, axis == 2 ? 1.0f : 0.0f};
  const Quat expected = Quat::from_axis_angle(a, static_cast<float>(90.0 / kRadToDeg));
  EXPECT_LT(angle_deg(q_end, expected), 0.01);
  // Labels: rotate between 5 and 10.5 s, still elsewhere.
  for (const SimFrame& f : frames) {
    const bool turning = f.row.t_s >= 5.0 && f.row.t_s < 10.5;
    EXPECT_EQ(f.row.label, turning ? "rotate" : "still") << f.row.t_s;
    EXPECT_EQ(f.row.true_moving, turning ? 1 : 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Axes, IdealRotation, ::testing::Values(0, 1, 2));

// accel = R^T (p'' + g): p'' from differentiating the truth velocity between
// neighbouring samples at 1 kHz, for the scenarios that translate.
TEST(MotionSimulator, IdealAccelIsSpecificForceOfTruth) {
  for (const std::string name : {"walk_pocket", "shake", "lift"}) {
    SimSettings s = ideal();
    s.imu_rate_hz = 1000.0;
    s.baro_rate_hz = 0.0;
    const std::vector<SimFrame> f = run(name, s);
    double worst = 0.0;
    for (std::size_t i = 1; i + 1 < f.size(); ++i) {
      const double dt = f[i + 1].row.t_s - f[i - 1].row.t_s;
      const Vec3 a_fd = (f[i + 1].true_velocity_mps - f[i - 1].true_velocity_mps) /
                        static_cast<float>(dt);
      const Vec3 expected = f[i].row.true_q.rotate_inverse(a_fd + Vec3{0.0f, 0.0f, float(kG)});
      worst = std::max(worst, double((f[i].row.accel_mps2 - expected).norm()));
    }
    EXPECT_LT(worst, 0.01) << name;
  }
}

TEST(MotionSimulator, IdealWalkWorldAccelAveragesToZero) {
  const std::vector<SimFrame> f = run("walk_pocket", ideal());
  Vec3 sum;
  int n = 0;
  double rest_worst = 0.0;
  for (const SimFrame& fr : f) {
    if (!fr.imu) continue;
    const Vec3 world = fr.row.true_q.rotate(fr.row.accel_mps2) - Vec3{0.0f, 0.0f, float(kG)};
    sum += world;
    ++n;
    if (fr.row.t_s < 4.5 || fr.row.t_s > 55.5)
      rest_worst = std::max(rest_worst, std::fabs(double(fr.row.accel_mps2.norm()) - kG));
  }
  const Vec3 mean = sum / static_cast<float>(n);
  EXPECT_LT(mean.norm(), 0.01);  // starts and ends at rest
  EXPECT_LT(rest_worst, 1e-4);
}

TEST(MotionSimulator, WalkStepsMatchMetadataAndCadence) {
  SimSettings s;  // errors on
  MotionSimulator sim;
  std::string error;
  ASSERT_TRUE(sim.init("walk_pocket", s, &error)) << error;
  std::vector<double> steps;
  std::vector<std::string> labels;
  SimFrame f;
  int64_t last_us = -1;
  Vec3 gyro_rest;
  int n_rest = 0;
  while (sim.next(f)) {
    EXPECT_GT(f.row.t_us, last_us);
    last_us = f.row.t_us;
    if (f.row.event == "step") {
      EXPECT_TRUE(f.imu);
      EXPECT_EQ(f.row.label, "walking");
      steps.push_back(f.row.t_s);
    }
    if (f.imu && f.row.t_s < 4.5) {
      gyro_rest += f.row.gyro_rps;
      ++n_rest;
    }
  }
  EXPECT_EQ(sim.true_steps(), 90u);
  ASSERT_EQ(steps.size(), sim.true_steps());
  const double cadence_hz = (steps.size() - 1) / (steps.back() - steps.front());
  EXPECT_NEAR(cadence_hz, 1.8, 0.01);
  EXPECT_NEAR(steps.front(), 5.0 + 0.5 / 1.8, 0.02);
  bool listed = false;
  for (const auto& kv : sim.metadata()) {
    if (kv.first != "true_steps") continue;
    EXPECT_EQ(kv.second, "90");
    listed = true;
  }
  EXPECT_TRUE(listed);
  // At rest the gyro reads its bias, whose magnitude the settings give.
  const Vec3 bias = gyro_rest / static_cast<float>(n_rest);
  EXPECT_NEAR(bias.norm(), s.errors.gyro_bias_rps, 0.25 * s.errors.gyro_bias_rps);
}

TEST(MotionSimulator, WalkIsRealisticGait) {
  const std::vector<SimFrame> f = run("walk_pocket", ideal());
  double z_min = 1e9, z_max = -1e9, swing_max = 0.0;
  for (const SimFrame& fr : f) {
    if (!fr.imu || fr.row.t_s < 10.0 || fr.row.t_s > 50.0) continue;
    z_min = std::min(z_min, double(fr.true_position_m.z));
    z_max = std::max(z_max, double(fr.true_position_m.z));
    swing_max = std::max(swing_max, double(fr.row.gyro_rps.norm()));
  }
  // Vertical travel of the phone: hip bounce 4 cm plus the thigh's swing.
  EXPECT_GT(z_max - z_min, 0.03);
  EXPECT_LT(z_max - z_min, 0.10);
  EXPECT_GT(swing_max, 1.5);  // thigh swing +-25 deg at 0.9 Hz: ~2.5 rad/s peak
  EXPECT_LT(swing_max, 4.0);
  // 90 steps of 0.7 m, less the speed ramps at start and stop.
  const Vec3 start = f.front().true_position_m, end = f.back().true_position_m;
  const Vec3 d = end - start;
  EXPECT_GT(std::hypot(d.x, d.y), 40.0);  // turns +90 then -90: a dog-leg path
}

TEST(MotionSimulator, LiftPressureFollowsAltitude) {
  const std::vector<SimFrame> f = run("lift", ideal());
  double p_bottom = 0.0, p_top = 0.0, h_bottom = 0.0, h_top = 0.0, h_min = 1e9, h_max = -1e9;
  for (const SimFrame& fr : f) {
    h_min = std::min(h_min, fr.true_altitude_m);
    h_max = std::max(h_max, fr.true_altitude_m);
    if (!fr.baro) continue;
    if (fr.row.t_s < 4.0) {
      p_bottom = fr.row.pressure_hpa;
      h_bottom = fr.true_altitude_m;
    }
    if (fr.row.t_s > 20.0 && fr.row.t_s < 25.0) {
      p_top = fr.row.pressure_hpa;
      h_top = fr.true_altitude_m;
    }
    if (fr.row.t_s > 5.5 && fr.row.t_s < 17.0) {
      EXPECT_EQ(fr.row.label, "lift_up");
    }
    if (fr.row.t_s > 28.0 && fr.row.t_s < 39.5) {
      EXPECT_EQ(fr.row.label, "lift_down");
    }
  }
  EXPECT_NEAR(h_max - h_min, 4 * 3.0, 1e-3);  // documented: 4 floors of 3 m
  EXPECT_NEAR(h_top - h_bottom, 12.0, 1e-3);
  const double hpa_per_m = (p_bottom - p_top) / (h_top - h_bottom);
  EXPECT_NEAR(hpa_per_m, 0.118, 0.003);
  EXPECT_NEAR(p_bottom, 1000.0 - 1.2 * 0.118, 0.05);  // floor at ~1000 hPa, phone at 1.2 m
  // Smooth profile: documented cruise 1.2 m/s and peak 0.96 m/s^2.
  double v_max = 0.0, a_max = 0.0;
  for (const SimFrame& fr : f) {
    v_max = std::max(v_max, std::fabs(double(fr.true_velocity_mps.z)));
    a_max = std::max(a_max, std::fabs(double(fr.true_accel_mps2.z)));
  }
  EXPECT_NEAR(v_max, 1.2, 1e-3);
  EXPECT_NEAR(a_max, 2.0 * 1.2 / 2.5, 1e-3);
}

TEST(MotionSimulator, LiftWithErrorsStillShowsTheRise) {
  const std::vector<SimFrame> f = run("lift", SimSettings{});
  double bottom = 0.0, top = 0.0;
  int nb = 0, nt = 0;
  for (const SimFrame& fr : f) {
    if (!fr.baro) continue;
    if (fr.row.t_s < 5.0) {
      bottom += fr.row.pressure_hpa;
      ++nb;
    }
    if (fr.row.t_s > 17.5 && fr.row.t_s < 27.5) {
      top += fr.row.pressure_hpa;
      ++nt;
    }
  }
  ASSERT_GT(nb, 0);
  ASSERT_GT(nt, 0);
  EXPECT_NEAR(bottom / nb - top / nt, 12.0 * 0.118, 0.1);
}

TEST(MotionSimulator, StandardAtmosphere) {
  EXPECT_NEAR(standard_pressure_hpa(0.0), 1013.25, 1e-9);
  EXPECT_NEAR(standard_pressure_hpa(110.8), 1000.0, 0.02);
  EXPECT_NEAR(standard_altitude_m(standard_pressure_hpa(1234.5)), 1234.5, 1e-6);
  // Near sea level the gradient is ~0.12 hPa/m.
  EXPECT_NEAR(standard_pressure_hpa(0.0) - standard_pressure_hpa(1.0), 0.12, 0.005);
}

TEST(MotionSimulator, ShakeProfile) {
  const std::vector<SimFrame> f = run("shake", ideal());
  int events = 0;
  double peak = 0.0;
  for (const SimFrame& fr : f) {
    if (fr.row.event == "shake") {
      ++events;
      EXPECT_NEAR(fr.row.t_s, 5.0, 0.011);
    }
    const bool shaking = fr.row.t_s >= 5.0 && fr.row.t_s < 6.5;
    EXPECT_EQ(fr.row.label, shaking ? "shake" : "still");
    if (fr.imu) peak = std::max(peak, double(fr.true_accel_mps2.norm()));
  }
  EXPECT_EQ(events, 1);
  EXPECT_GT(peak, 12.0);
  EXPECT_LT(peak, 20.0);
}

bool same_rows(const std::vector<SimFrame>& a, const std::vector<SimFrame>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const log::LogRow &x = a[i].row, &y = b[i].row;
    if (x.t_us != y.t_us || x.accel_mps2.x != y.accel_mps2.x || x.gyro_rps.z != y.gyro_rps.z ||
        x.mag_ut.y != y.mag_ut.y || x.pressure_hpa != y.pressure_hpa || x.label != y.label ||
        x.event != y.event)
      return false;
  }
  return true;
}

TEST(MotionSimulator, SeedDeterminesOutput) {
  SimSettings s;
  s.duration_s = 5.0;
  const std::vector<SimFrame> a = run("walk_pocket", s), b = run("walk_pocket", s);
  EXPECT_TRUE(same_rows(a, b));
  s.seed = 2;
  const std::vector<SimFrame> c = run("walk_pocket", s);
  EXPECT_FALSE(same_rows(a, c));
  // Independent streams: turning the magnetometer off leaves the IMU alone.
  s.seed = 1;
  s.mag = false;
  const std::vector<SimFrame> d = run("walk_pocket", s);
  ASSERT_EQ(a.size(), d.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_FALSE(d[i].row.has_mag);
    EXPECT_EQ(a[i].row.gyro_rps.x, d[i].row.gyro_rps.x);
  }
}

TEST(MotionSimulator, TimelineAndRates) {
  SimSettings s;  // jitter on
  for (const std::string& name : scenario_names()) {
    MotionSimulator sim;
    ASSERT_TRUE(sim.init(name, s, nullptr));
    SimFrame f;
    int64_t last = -1;
    uint64_t imu = 0, baro = 0, line = 0;
    while (sim.next(f)) {
      ASSERT_GT(f.row.t_us, last) << name;
      last = f.row.t_us;
      EXPECT_EQ(f.row.line, ++line);
      EXPECT_EQ(f.row.t_s, static_cast<double>(f.row.t_us) / kUsPerS);
      EXPECT_TRUE(f.imu || f.baro);
      EXPECT_EQ(f.row.has_accel, f.imu);
      EXPECT_EQ(f.row.has_truth, f.imu);
      EXPECT_EQ(f.row.has_pressure, f.baro);
      if (f.imu) {
        EXPECT_NEAR(f.row.true_q.norm(), 1.0, 1e-5);
      }
      imu += f.imu;
      baro += f.baro;
    }
    EXPECT_EQ(imu, static_cast<uint64_t>(std::llround(sim.duration_s() * s.imu_rate_hz))) << name;
    EXPECT_EQ(baro, static_cast<uint64_t>(std::llround(sim.duration_s() * s.baro_rate_hz))) << name;
    EXPECT_LT(static_cast<double>(last) / kUsPerS, sim.duration_s());
  }
}

TEST(MotionSimulator, DurationAndNoBarometer) {
  SimSettings s = ideal();
  s.duration_s = 70.0;  // 10 s past the walk's end, at rest
  s.baro_rate_hz = 0.0;
  MotionSimulator sim;
  ASSERT_TRUE(sim.init("walk_pocket", s, nullptr));
  EXPECT_FALSE(sim.columns().pressure);
  EXPECT_EQ(sim.true_steps(), 90u);
  SimFrame f, last;
  while (sim.next(f)) {
    EXPECT_FALSE(f.baro);
    last = f;
  }
  EXPECT_GT(last.row.t_s, 69.9);
  EXPECT_NEAR(last.row.accel_mps2.norm(), kG, 1e-4);
  // A shorter run cuts the walk and counts only the steps it contains.
  s.duration_s = 10.0;
  ASSERT_TRUE(sim.init("walk_pocket", s, nullptr));
  EXPECT_EQ(sim.true_steps(), 9u);  // heel strikes at 5.28 + k/1.8 < 10
}

TEST(MotionSimulator, WriteLogRoundTrip) {
  const std::string path = ::testing::TempDir() + "kinema_sim_walk.csv.gz";
  SimSettings s;
  s.duration_s = 20.0;
  std::string error;
  ASSERT_TRUE(write_log("walk_pocket", s, path, &error)) << error;
  log::LabelledLogReader reader;
  ASSERT_TRUE(reader.open(path)) << reader.error();
  EXPECT_EQ(reader.meta("format"), "kinema-log 1");
  EXPECT_EQ(reader.meta("dataset"), "kinema-sim");
  EXPECT_EQ(reader.meta("trial"), "walk_pocket");
  EXPECT_EQ(reader.meta("device"), "phone");
  EXPECT_EQ(reader.meta("position"), "front_pocket");
  EXPECT_EQ(reader.meta("rate_hz"), "100");
  EXPECT_EQ(reader.meta("seed"), "1");
  EXPECT_EQ(reader.meta("true_steps"), "27");  // strikes at 5.28 + k/1.8 < 20
  EXPECT_FALSE(reader.meta("licence").empty());
  EXPECT_TRUE(reader.has_truth());
  EXPECT_TRUE(reader.has_mag());
  EXPECT_TRUE(reader.has_column("p"));
  EXPECT_TRUE(reader.has_column("label"));
  EXPECT_TRUE(reader.has_column("event"));
  std::vector<SimFrame> frames = run("walk_pocket", s);
  log::LogRow row;
  std::size_t i = 0, steps = 0;
  while (reader.next(row)) {
    ASSERT_LT(i, frames.size());
    const log::LogRow& w = frames[i++].row;
    EXPECT_EQ(row.t_us, w.t_us);
    EXPECT_EQ(row.has_accel, w.has_accel);
    EXPECT_EQ(row.has_pressure, w.has_pressure);
    EXPECT_NEAR(row.accel_mps2.y, w.accel_mps2.y, 1e-4);
    EXPECT_EQ(row.label, w.label);
    EXPECT_EQ(row.event, w.event);
    steps += row.event == "step";
  }
  EXPECT_EQ(reader.stats().skipped, 0u);
  EXPECT_EQ(i, frames.size());
  EXPECT_EQ(steps, 27u);
  std::remove(path.c_str());

  EXPECT_FALSE(write_log("walk_pocket", s, "/nonexistent-dir/x.csv", &error));
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace kinema::sim
