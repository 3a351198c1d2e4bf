// kinema — unit quaternion for attitude.
//
// Convention (seed document, appendix "Quaternion"): q = [w, x, y, z] =
// [q0, q1, q2, q3], Hamilton product, and a vector z is rotated by
// Z' = q * Z * q^-1. kinema's attitude quaternion rotates device-frame vectors
// into the world frame (East-North-Up), as `true_q*` in the labelled logs.
#pragma once
#include <cmath>

#include "engine/vec3.hpp"

namespace kinema {

struct Quat {
  float w = 1.0f, x = 0.0f, y = 0.0f, z = 0.0f;

  constexpr Quat() = default;
  constexpr Quat(float w_, float x_, float y_, float z_) : w(w_), x(x_), y(y_), z(z_) {}

  static constexpr Quat identity() { return {}; }

  /// Rotation by `angle_rad` about the unit vector `axis` (right-handed).
  static Quat from_axis_angle(const Vec3& axis, float angle_rad) {
    const float h = 0.5f * angle_rad;
    const float s = std::sin(h);
    return {std::cos(h), axis.x * s, axis.y * s, axis.z * s};
  }

  /// Quaternion of the rotation vector `rv_rad` (axis * angle).
  static Quat from_rotation_vector(const Vec3& rv_rad) {
    const float angle = rv_rad.norm();
    if (angle < 1e-6f) {
      // Second-order series avoids 0/0 and keeps the result unit to float precision.
      return Quat{1.0f - angle * angle / 8.0f, 0.5f * rv_rad.x, 0.5f * rv_rad.y, 0.5f * rv_rad.z}
          .normalized();
    }
    return from_axis_angle(rv_rad / angle, angle);
  }

  /// Hamilton product (seed, "Quaternion Algebra": q . p = Q [p0; p]).
  constexpr Quat operator*(const Quat& p) const {
    return {w * p.w - x * p.x - y * p.y - z * p.z,
            w * p.x + x * p.w + y * p.z - z * p.y,
            w * p.y - x * p.z + y * p.w + z * p.x,
            w * p.z + x * p.y - y * p.x + z * p.w};
  }
  constexpr Quat operator-() const { return {-w, -x, -y, -z}; }
  constexpr Quat conjugate() const { return {w, -x, -y, -z}; }
  constexpr float dot(const Quat& o) const { return w * o.w + x * o.x + y * o.y + z * o.z; }
  constexpr float norm_sq() const { return dot(*this); }
  float norm() const { return std::sqrt(norm_sq()); }
  Quat normalized() const {
    const float n = norm();
    if (!(n > 0.0f)) return identity();
    const float k = 1.0f / n;
    return {w * k, x * k, y * k, z * k};
  }
  constexpr Vec3 vec() const { return {x, y, z}; }

  /// q * [0, v] * q^-1 without building the intermediate quaternions:
  /// v' = v + 2w (u x v) + 2 u x (u x v), u = vector part (unit q assumed).
  constexpr Vec3 rotate(const Vec3& v) const {
    const Vec3 u{x, y, z};
    const Vec3 t = u.cross(v) * 2.0f;
    return v + t * w + u.cross(t);
  }
  /// Inverse rotation q^-1 * [0, v] * q (world to device for the attitude).
  constexpr Vec3 rotate_inverse(const Vec3& v) const { return conjugate().rotate(v); }
};

/// Angle in radians of the rotation between two attitudes; q and -q are equal.
inline float angle_between(const Quat& a, const Quat& b) {
  float c = std::fabs(a.dot(b));
  if (c > 1.0f) c = 1.0f;
  return 2.0f * std::acos(c);
}

}  // namespace kinema
