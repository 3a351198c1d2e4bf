// kinema — sensor sample types entering the engine.
//
// Time stamps are int64 microseconds in the source's own time base (a
// recording's `t` column times 1e6, a kernel time stamp, a tick counter).
// Each sensor runs at its own rate; the pipeline takes them in time order.
#pragma once
#include <cstdint>

#include "engine/vec3.hpp"

namespace kinema {

/// One inertial sample: accelerometer and gyroscope taken together, with an
/// optional magnetometer reading taken at (about) the same instant.
struct ImuSample {
  int64_t t_us = 0;
  Vec3 accel_mps2;      ///< device frame, gravity included (reads +g up at rest)
  Vec3 gyro_rps;        ///< device frame, right-handed, rad/s
  Vec3 mag_ut;          ///< device frame, microtesla; valid only if has_mag
  bool has_gyro = true; ///< false for accelerometer-only devices
  bool has_mag = false;
};

/// One barometer sample.
struct BaroSample {
  int64_t t_us = 0;
  float pressure_hpa = 0.0f;
};

}  // namespace kinema
