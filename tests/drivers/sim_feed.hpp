// One simulated row into a pipeline, as the simulator-driven detector tests
// feed it: the IMU sample with or without its gyroscope (a gyroscope-less
// device takes the detectors' accelerometer-only paths), and the barometer
// reading when the row has one and the test wants it.
#pragma once
#include "drivers/sim/motion_simulator.hpp"
#include "engine/pipeline.hpp"

namespace kinema::test {

inline void push_sim_frame(Pipeline& p, const sim::SimFrame& f, bool gyro, bool baro = true) {
  if (f.imu) {
    ImuSample x;
    x.t_us = f.row.t_us;
    x.accel_mps2 = f.row.accel_mps2;
    x.has_gyro = gyro;
    x.gyro_rps = f.row.gyro_rps;
    p.push_imu(x);
  }
  if (baro && f.baro) p.push_baro(BaroSample{f.row.t_us, static_cast<float>(f.row.pressure_hpa)});
}

}  // namespace kinema::test
