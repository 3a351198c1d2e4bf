// kinema tests — synthetic sensor samples of a rigid body with a known
// attitude, and attitude-error measures, shared by the engine and driver
// tests and the benchmarks. Header-only; test code, so double precision is
// used wherever it makes a measure exact.
#pragma once
#include <cmath>
#include <cstdint>

#include "engine/attitude.hpp"
#include "engine/quaternion.hpp"
#include "engine/samples.hpp"
#include "engine/vec3.hpp"

namespace kinema::test {

constexpr double kMicrosPerSecond = 1e6;
constexpr double kDegPerRadD = 180.0 / 3.14159265358979323846;

/// A mid-latitude Earth field in ENU: 50 uT, dip 53 deg (north, down).
constexpr Vec3 kEarthField_ut{0.0f, 30.0f, -40.0f};
/// World up, the direction an accelerometer at rest reads gravity along.
constexpr Vec3 kUp{0.0f, 0.0f, 1.0f};

/// Converts seconds to the engine's microsecond time stamps.
inline int64_t to_us(double t_s) { return static_cast<int64_t>(std::llround(t_s * kMicrosPerSecond)); }

/// What exact sensors on a rigid body read: `q` is the device -> ENU attitude,
/// `rate_rps` the body rate in the device frame (`gyro_bias_rps` is added),
/// `field_ut` the world magnetic field (ENU). The accelerometer reads the
/// reaction to gravity plus the world-frame kinematic acceleration.
struct RigidBodyReading {
  Quat q;
  Vec3 rate_rps;
  Vec3 gyro_bias_rps;
  Vec3 linear_accel_world_mps2;
  Vec3 field_ut = kEarthField_ut;
  bool has_mag = true;
};

inline ImuSample imu_sample(int64_t t_us, const RigidBodyReading& r) {
  ImuSample s;
  s.t_us = t_us;
  s.accel_mps2 = r.q.rotate_inverse(r.linear_accel_world_mps2 + kUp * kStandardGravity_mps2);
  s.gyro_rps = r.rate_rps + r.gyro_bias_rps;
  s.mag_ut = r.q.rotate_inverse(r.field_ut);
  s.has_mag = r.has_mag;
  return s;
}

/// A device lying still in attitude `q` (ideal sensors apart from `gyro_bias_rps`).
inline ImuSample still_sample(int64_t t_us, const Quat& q, const Vec3& gyro_bias_rps = {}) {
  RigidBodyReading r;
  r.q = q;
  r.gyro_bias_rps = gyro_bias_rps;
  return imu_sample(t_us, r);
}

/// Heading and inclination parts of the attitude error e = q_est * conj(q_true)
/// as BROAD defines them (Laidig et al., Data 6(7):72, 2021; the same split as
/// apps/kinema/attitude_score.cpp): heading = 2 atan|z/w|, inclination =
/// 2 acos sqrt(w^2 + z^2), total = 2 acos|w|. Degrees, computed in double
/// because float acos cannot resolve angles below ~0.04 deg near 1.
struct AttitudeError {
  double total_deg = 0.0, heading_deg = 0.0, inclination_deg = 0.0;
};

inline AttitudeError attitude_error(const Quat& q_est, const Quat& q_true) {
  const Quat e = q_est * q_true.conjugate();
  const double w = std::fabs(static_cast<double>(e.w));
  const double x = e.x, y = e.y, z = std::fabs(static_cast<double>(e.z));
  const double vec_norm = std::sqrt(x * x + y * y + z * z);
  AttitudeError out;
  out.total_deg = 2.0 * std::atan2(vec_norm, w) * kDegPerRadD;
  out.heading_deg = 2.0 * std::atan2(z, w) * kDegPerRadD;
  out.inclination_deg = 2.0 * std::atan2(std::sqrt(x * x + y * y), std::sqrt(w * w + z * z)) *
                        kDegPerRadD;
  return out;
}

/// Signed heading error in degrees (rotation of q_est relative to q_true about
/// world up, counter-clockwise positive), in (-180, 180].
inline double signed_heading_error_deg(const Quat& q_est, const Quat& q_true) {
  Quat e = q_est * q_true.conjugate();
  if (e.w < 0.0f) e = -e;
  return 2.0 * std::atan2(static_cast<double>(e.z), static_cast<double>(e.w)) * kDegPerRadD;
}

/// Root mean square of a stream of values.
class Rms {
 public:
  void add(double v) { sum_sq_ += v * v; ++n_; }
  double value() const { return n_ > 0 ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : 0.0; }
  uint64_t count() const { return n_; }

 private:
  double sum_sq_ = 0.0;
  uint64_t n_ = 0;
};

}  // namespace kinema::test
