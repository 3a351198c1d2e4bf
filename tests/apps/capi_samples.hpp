// kinema tests — simulated input for the C API tests: a scenario of
// drivers/sim as the C API's samples, in the order `kinema events` pushes
// them (per row the barometer first, then the IMU). Test code: allocates.
#pragma once
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "apps/embedded/kinema.h"
#include "drivers/sim/motion_simulator.hpp"
#include "engine/samples.hpp"

namespace kinema::test {

struct CapiInput {
  bool has_baro = false;
  bool has_imu = false;
  int64_t t_us = 0;
  float pressure_hpa = 0.0f;
  kinema_imu_sample imu{};
};

inline void put3(const Vec3& v, float out[3]) {
  out[0] = v.x;
  out[1] = v.y;
  out[2] = v.z;
}

/// The rows of `scenario` (default settings, seed 1) as C API input.
inline std::vector<CapiInput> simulated_input(const std::string& scenario, double duration_s) {
  sim::SimSettings settings;
  settings.duration_s = duration_s;
  std::vector<CapiInput> input;
  std::string error;
  const bool ok = sim::simulate(scenario, settings, [&](const sim::SimFrame& f) {
    CapiInput in;
    in.t_us = f.row.t_us;
    in.has_baro = f.row.has_pressure;
    in.pressure_hpa = static_cast<float>(f.row.pressure_hpa);
    in.has_imu = f.row.has_accel;
    in.imu.t_us = f.row.t_us;
    put3(f.row.accel_mps2, in.imu.accel_mps2);
    in.imu.has_gyro = f.row.has_gyro ? 1 : 0;
    if (f.row.has_gyro) put3(f.row.gyro_rps, in.imu.gyro_rps);
    in.imu.has_mag = f.row.has_mag ? 1 : 0;
    if (f.row.has_mag) put3(f.row.mag_ut, in.imu.mag_ut);
    input.push_back(in);
  }, &error);
  EXPECT_TRUE(ok) << error;
  return input;
}

/// The C API sample as the engine's.
inline ImuSample engine_sample(const kinema_imu_sample& c) {
  ImuSample s;
  s.t_us = c.t_us;
  s.accel_mps2 = {c.accel_mps2[0], c.accel_mps2[1], c.accel_mps2[2]};
  s.has_gyro = c.has_gyro != 0;
  s.gyro_rps = {c.gyro_rps[0], c.gyro_rps[1], c.gyro_rps[2]};
  s.has_mag = c.has_mag != 0;
  s.mag_ut = {c.mag_ut[0], c.mag_ut[1], c.mag_ut[2]};
  return s;
}

}  // namespace kinema::test
