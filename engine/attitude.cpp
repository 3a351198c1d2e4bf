// kinema — attitude representations; see attitude.hpp for the conventions.
#include "engine/attitude.hpp"

#include <cmath>

namespace kinema {
namespace {

/// asin with its argument clamped to [-1, 1]: products of float matrix
/// elements can exceed 1 by a few ulp, and asin would then return NaN.
float clamped_asin(float s) {
  if (s > 1.0f) s = 1.0f;
  if (s < -1.0f) s = -1.0f;
  return std::asin(s);
}

/// q or -q, whichever has w >= 0 (both are the same rotation; seed,
/// "Quaternion <=> Rotation Matrix", last paragraph).
Quat with_nonnegative_w(const Quat& q) { return q.w < 0.0f ? -q : q; }

/// Axes of the seed's elementary quaternions ("Quaternion <=> Euler Angles"):
/// q_psi turns about z, q_theta about x and q_phi about y.
constexpr Vec3 kAxisX{1.0f, 0.0f, 0.0f};
constexpr Vec3 kAxisY{0.0f, 1.0f, 0.0f};
constexpr Vec3 kAxisZ{0.0f, 0.0f, 1.0f};

/// Below this norm of the quaternion's vector part the rotation angle is so
/// small that axis = v/|v| is ill-conditioned; first-order series is used.
constexpr float kSmallVectorPart = 1e-7f;

constexpr float kFullTurn_deg = 360.0f;

}  // namespace

Mat3 rotation_matrix(const Quat& q) {
  // Seed, "Quaternion <=> Rotation Matrix", matrix R (checked: R*v == q.rotate(v)).
  const float w = q.w, x = q.x, y = q.y, z = q.z;
  Mat3 r;
  r.m[0][0] = w * w + x * x - y * y - z * z;
  r.m[0][1] = 2.0f * (x * y - w * z);
  r.m[0][2] = 2.0f * (x * z + w * y);
  r.m[1][0] = 2.0f * (w * z + x * y);
  r.m[1][1] = w * w - x * x + y * y - z * z;
  r.m[1][2] = 2.0f * (y * z - w * x);
  r.m[2][0] = 2.0f * (x * z - w * y);
  r.m[2][1] = 2.0f * (y * z + w * x);
  r.m[2][2] = w * w - x * x - y * y + z * z;
  return r;
}

Quat quat_from_rotation_matrix(const Mat3& R) {
  // Shepperd (1978). From the entries of R above:
  //   4w^2 = 1 + r00 + r11 + r22,  4x^2 = 1 + r00 - r11 - r22,
  //   4y^2 = 1 - r00 + r11 - r22,  4z^2 = 1 - r00 - r11 + r22,
  // and the off-diagonal sums/differences give the products 4wx, 4xy, ...
  // Taking the square root for the largest component keeps the divisor
  // >= 1/2, so the result is accurate for every rotation. The seed's
  // q0 = sqrt(1 + trace)/2, q1 = (a23 - a32)/(4 q0), ... is the w branch
  // written with A = R^T; it divides by ~0 near 180 degrees.
  const auto& r = R.m;
  const float trace = r[0][0] + r[1][1] + r[2][2];
  Quat q;
  if (trace >= r[0][0] && trace >= r[1][1] && trace >= r[2][2]) {
    const float four_w = 2.0f * std::sqrt(1.0f + trace);
    q = {0.25f * four_w, (r[2][1] - r[1][2]) / four_w, (r[0][2] - r[2][0]) / four_w,
         (r[1][0] - r[0][1]) / four_w};
  } else if (r[0][0] >= r[1][1] && r[0][0] >= r[2][2]) {
    const float four_x = 2.0f * std::sqrt(1.0f + r[0][0] - r[1][1] - r[2][2]);
    q = {(r[2][1] - r[1][2]) / four_x, 0.25f * four_x, (r[0][1] + r[1][0]) / four_x,
         (r[0][2] + r[2][0]) / four_x};
  } else if (r[1][1] >= r[2][2]) {
    const float four_y = 2.0f * std::sqrt(1.0f - r[0][0] + r[1][1] - r[2][2]);
    q = {(r[0][2] - r[2][0]) / four_y, (r[0][1] + r[1][0]) / four_y, 0.25f * four_y,
         (r[1][2] + r[2][1]) / four_y};
  } else {
    const float four_z = 2.0f * std::sqrt(1.0f - r[0][0] - r[1][1] + r[2][2]);
    q = {(r[1][0] - r[0][1]) / four_z, (r[0][2] + r[2][0]) / four_z,
         (r[1][2] + r[2][1]) / four_z, 0.25f * four_z};
  }
  return with_nonnegative_w(q.normalized());
}

Mat3 seed_matrix_A(const Euler213& e) {
  // Seed, "Euler Angles <=> Rotation Matrix", elements a_ij. Numerically
  // A = C_y(phi) C_x(theta) C_z(psi) with C_k(a) = R_k(a)^T the frame
  // (world-to-device) rotation about axis k; the seed's printed R_theta and
  // R_phi neither have these axes nor multiply to A.
  const float cps = std::cos(e.yaw_rad), sps = std::sin(e.yaw_rad);
  const float cth = std::cos(e.pitch_rad), sth = std::sin(e.pitch_rad);
  const float cph = std::cos(e.roll_rad), sph = std::sin(e.roll_rad);
  Mat3 a;
  a.m[0][0] = cph * cps - sph * sth * sps;
  a.m[0][1] = cph * sps + sph * sth * cps;
  a.m[0][2] = -cth * sph;
  a.m[1][0] = -cth * sps;
  a.m[1][1] = cth * cps;
  a.m[1][2] = sth;
  a.m[2][0] = sph * cps + cph * sth * sps;
  a.m[2][1] = sph * sps - cph * sth * cps;
  a.m[2][2] = cth * cph;
  return a;
}

Euler213 euler213_from_matrix(const Mat3& A) {
  // Seed: phi = atan2(-a13, a33), theta = asin(a23), psi = atan2(-a21, a22).
  const auto& a = A.m;
  Euler213 e;
  e.roll_rad = std::atan2(-a[0][2], a[2][2]);
  e.pitch_rad = clamped_asin(a[1][2]);
  e.yaw_rad = std::atan2(-a[1][0], a[1][1]);
  return e;
}

Euler213 euler213_from_quat(const Quat& q) {
  // The seed's quaternion -> Euler formulas are exactly the a_ij of A = R^T
  // written out in q (checked in the tests), so go through the matrix rather
  // than duplicate them.
  return euler213_from_matrix(rotation_matrix(q).transposed());
}

Quat quat_from_euler213(const Euler213& e) {
  // Device-to-world: v_world = q_psi (q_theta (q_phi v q_phi^-1) q_theta^-1)
  // q_psi^-1, the rotations about the moving axes composed right to left.
  const Quat q_psi = Quat::from_axis_angle(kAxisZ, e.yaw_rad);
  const Quat q_theta = Quat::from_axis_angle(kAxisX, e.pitch_rad);
  const Quat q_phi = Quat::from_axis_angle(kAxisY, e.roll_rad);
  return with_nonnegative_w(q_psi * q_theta * q_phi);
}

Vec3 rotation_vector(const Quat& q) {
  // With w >= 0 the half angle atan2(|v|, w) lies in [0, pi/2], so the angle
  // is in [0, pi]; atan2 stays accurate near 0 and near pi, unlike acos(w).
  const Quat u = with_nonnegative_w(q.normalized());
  const Vec3 v = u.vec();
  const float sin_half = v.norm();
  if (sin_half < kSmallVectorPart) return v * (2.0f / u.w);  // angle ~ 2|v|
  const float angle_rad = 2.0f * std::atan2(sin_half, u.w);
  return v * (angle_rad / sin_half);
}

Vec3 android_rotation_vector(const Quat& q) { return with_nonnegative_w(q.normalized()).vec(); }

AndroidOrientation android_orientation(const Mat3& R) {
  // android.hardware.SensorManager.getOrientation() with R[i][j] = R[3i + j].
  const auto& r = R.m;
  AndroidOrientation o;
  float azimuth_deg = std::atan2(r[0][1], r[1][1]) * kDegPerRad;
  if (azimuth_deg < 0.0f) azimuth_deg += kFullTurn_deg;
  // -tiny + 360 rounds to 360 in float; keep the half-open range [0, 360).
  if (azimuth_deg >= kFullTurn_deg) azimuth_deg = 0.0f;
  o.azimuth_deg = azimuth_deg;
  o.pitch_deg = clamped_asin(-r[2][1]) * kDegPerRad;
  o.roll_deg = std::atan2(-r[2][0], r[2][2]) * kDegPerRad;
  return o;
}

AndroidOrientation android_orientation(const Quat& q) { return android_orientation(rotation_matrix(q)); }

Vec3 gravity_in_device(const Quat& q, float gravity_mps2) {
  return q.rotate_inverse(Vec3{0.0f, 0.0f, gravity_mps2});
}

Vec3 linear_accel_device(const Quat& q, const Vec3& accel_mps2, float gravity_mps2) {
  return accel_mps2 - gravity_in_device(q, gravity_mps2);
}

Vec3 linear_accel_world(const Quat& q, const Vec3& accel_mps2, float gravity_mps2) {
  return q.rotate(linear_accel_device(q, accel_mps2, gravity_mps2));
}

}  // namespace kinema
