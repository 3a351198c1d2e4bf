// Tests for engine/attitude.hpp and engine/altitude.hpp.
//
// Every formula of the seed appendix "Different Representations of Device
// Orientation" is checked numerically here, because several captions are
// slips. Slips found (and how kinema resolves them):
//  1. Figure 2 caption "Z-X'-Z'": the sequence described is Z-X'-Y'' (2,1,3).
//  2. R_theta is captioned "pitch, about y''" and R_phi "roll, about x''", but
//     pitch is about x and roll about y; moreover the three printed matrices
//     mix active (R_psi, R_phi) and frame (R_theta) forms and their product is
//     NOT the a_ij matrix. The a_ij list is A = C_y(phi) C_x(theta) C_z(psi)
//     with C_k = R_k^T (frame rotations): kinema trusts the a_ij list
//     (SeedPrintedFactorsDoNotMultiplyToA).
//  3. The 3x3 display of A has "a23" in position (3,2); it is a32.
//  4. q_A = q_phi . q_theta . q_psi: with the Hamilton product (the one the
//     seed defines) the seed's own expanded q_A is q_psi . q_theta . q_phi
//     (SeedExplicitQuaternionIsYawPitchRollProduct).
//  5. "Gravity = bottom row of A": with A world-to-device the gravity reaction
//     in device axes is A (0,0,1) = third COLUMN of A (a13, a23, a33), the
//     bottom row of R; the seed's bottom row depends on yaw, which gravity
//     cannot (GravityIsThirdColumnOfANotBottomRow).
//  6. "-q is Euler axis pointing to opposite direction with (180 - alpha)
//     degrees": -q is the axis -e with angle 360 - alpha (the same rotation).
//  7. The q-from-matrix formula (q0 = sqrt(1 + trace)/2, q1 = (a23 - a32)/4q0)
//     uses the a_ij of A, not R, and fails for q0 -> 0 (180 degrees): kinema
//     uses Shepperd's method on R.
//  8. Barometer: formula written with 1013.2 while 1013.25 hPa is named as
//     standard pressure: kinema uses a settable reference, default 1013.25.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/altitude.hpp"
#include "engine/attitude.hpp"

namespace kinema {
namespace {

constexpr float kTol = 1e-5f;          // float round-off on unit-size values
constexpr float kAngleTol_rad = 1e-5f;
// angle_between() is 2 acos(|dot|): a dot product a few ulp below 1 already
// reads 2 sqrt(2 k eps) ~ 1e-3 rad in float, so it is only a coarse check; the
// component-wise comparison next to it carries the kTol precision.
constexpr float kAngleBetweenTol_rad = 2e-3f;
constexpr float kHalfPi_rad = 0.5f * kPi_rad;
constexpr float kG = kStandardGravity_mps2;

const Vec3 kX{1.0f, 0.0f, 0.0f};
const Vec3 kY{0.0f, 1.0f, 0.0f};
const Vec3 kZ{0.0f, 0.0f, 1.0f};

void expect_vec_near(const Vec3& a, const Vec3& b, float tol = kTol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

void expect_mat_near(const Mat3& a, const Mat3& b, float tol = kTol) {
  for (int i = 0; i < Mat3::kDim; ++i) {
    for (int j = 0; j < Mat3::kDim; ++j) EXPECT_NEAR(a.m[i][j], b.m[i][j], tol) << i << "," << j;
  }
}

float max_abs_diff(const Mat3& a, const Mat3& b) {
  float d = 0.0f;
  for (int i = 0; i < Mat3::kDim; ++i) {
    for (int j = 0; j < Mat3::kDim; ++j) d = std::fmax(d, std::fabs(a.m[i][j] - b.m[i][j]));
  }
  return d;
}

/// Component-wise equality up to the q/-q ambiguity.
void expect_same_rotation(const Quat& a, const Quat& b, float tol = kTol) {
  const Quat bb = a.dot(b) < 0.0f ? -b : b;
  EXPECT_NEAR(a.w, bb.w, tol);
  EXPECT_NEAR(a.x, bb.x, tol);
  EXPECT_NEAR(a.y, bb.y, tol);
  EXPECT_NEAR(a.z, bb.z, tol);
  EXPECT_LT(angle_between(a, b), kAngleBetweenTol_rad);
}

/// Difference of two angles wrapped to (-pi, pi].
float angle_diff_rad(float a, float b) { return std::remainder(a - b, 2.0f * kPi_rad); }

Euler213 euler_deg(float yaw_deg, float pitch_deg, float roll_deg) {
  return {yaw_deg * kRadPerDeg, pitch_deg * kRadPerDeg, roll_deg * kRadPerDeg};
}

Mat3 rows(const Vec3& r0, const Vec3& r1, const Vec3& r2) { return Mat3::from_rows(r0, r1, r2); }

/// Grid of attitudes away from gimbal lock (|pitch| <= 84 deg).
template <typename F>
void for_each_grid_attitude(F&& f) {
  constexpr float kYawStep_deg = 35.0f, kPitchStep_deg = 12.0f, kRollStep_deg = 40.0f;
  constexpr float kYawStart_deg = -175.0f, kPitchLimit_deg = 84.0f, kRollStart_deg = -170.0f;
  for (float yaw = kYawStart_deg; yaw < 180.0f; yaw += kYawStep_deg) {
    for (float pitch = -kPitchLimit_deg; pitch <= kPitchLimit_deg; pitch += kPitchStep_deg) {
      for (float roll = kRollStart_deg; roll < 180.0f; roll += kRollStep_deg) {
        f(euler_deg(yaw, pitch, roll));
      }
    }
  }
}

// --- Seed formulas, transcribed literally for comparison -------------------

/// Seed "Quaternion <=> Euler Angles", expanded q_A.
Quat seed_explicit_qA(const Euler213& e) {
  const float c1 = std::cos(0.5f * e.roll_rad), s1 = std::sin(0.5f * e.roll_rad);
  const float c2 = std::cos(0.5f * e.pitch_rad), s2 = std::sin(0.5f * e.pitch_rad);
  const float c3 = std::cos(0.5f * e.yaw_rad), s3 = std::sin(0.5f * e.yaw_rad);
  return {c1 * c2 * c3 - s1 * s2 * s3, c1 * s2 * c3 - s1 * c2 * s3, c1 * s2 * s3 + s1 * c2 * c3,
          c1 * c2 * s3 + s1 * s2 * c3};
}

/// Seed "Quaternion <=> Euler Angles", inverse mapping.
Euler213 seed_euler_from_q(const Quat& q) {
  const float q0 = q.w, q1 = q.x, q2 = q.y, q3 = q.z;
  Euler213 e;
  e.roll_rad = std::atan2(-2 * q1 * q3 + 2 * q0 * q2, q3 * q3 - q2 * q2 - q1 * q1 + q0 * q0);
  e.pitch_rad = std::asin(2 * q2 * q3 + 2 * q0 * q1);
  e.yaw_rad = std::atan2(-2 * q1 * q2 + 2 * q0 * q3, q2 * q2 - q3 * q3 - q1 * q1 + q0 * q0);
  return e;
}

// --- Matrix / quaternion ----------------------------------------------------

TEST(Attitude, RotationMatrixMatchesQuaternionRotation) {
  const Quat q = Quat::from_axis_angle(Vec3{1.0f, -2.0f, 0.5f}.normalized(), 1.3f);
  const Mat3 R = rotation_matrix(q);
  const Vec3 v{0.2f, -0.7f, 1.9f};
  expect_vec_near(R * v, q.rotate(v));
  EXPECT_NEAR(R.determinant(), 1.0f, kTol);
  expect_mat_near(R * R.transposed(), Mat3::identity());
}

TEST(Attitude, QuarterTurnsAboutEachAxis) {
  // Yaw +90 deg: the device x axis points North, the device y axis West.
  const Mat3 Rz = rotation_matrix(Quat::from_axis_angle(kZ, kHalfPi_rad));
  expect_mat_near(Rz, rows({0, -1, 0}, {1, 0, 0}, {0, 0, 1}));
  expect_vec_near(Rz * kY, Vec3{-1, 0, 0});
  // Pitch +90 deg about x: top of the phone points up, screen faces South.
  const Mat3 Rx = rotation_matrix(Quat::from_axis_angle(kX, kHalfPi_rad));
  expect_mat_near(Rx, rows({1, 0, 0}, {0, 0, -1}, {0, 1, 0}));
  expect_vec_near(Rx * kY, kZ);
  // Roll +90 deg about y: the right edge points down.
  const Mat3 Ry = rotation_matrix(Quat::from_axis_angle(kY, kHalfPi_rad));
  expect_mat_near(Ry, rows({0, 0, 1}, {0, 1, 0}, {-1, 0, 0}));
  expect_vec_near(Ry * kX, Vec3{0, 0, -1});

  // The same quarter turns as (2,1,3) Euler angles.
  expect_same_rotation(quat_from_euler213(euler_deg(90, 0, 0)), Quat::from_axis_angle(kZ, kHalfPi_rad));
  expect_same_rotation(quat_from_euler213(euler_deg(0, 90, 0)), Quat::from_axis_angle(kX, kHalfPi_rad));
  expect_same_rotation(quat_from_euler213(euler_deg(0, 0, 90)), Quat::from_axis_angle(kY, kHalfPi_rad));
}

TEST(Attitude, QuatMatrixRoundTripIncludingNegatedQuaternion) {
  const Vec3 axes[] = {kX, kY, kZ, Vec3{1, 1, 0}.normalized(), Vec3{-1, 2, 3}.normalized(),
                       Vec3{0.3f, -0.1f, -0.9f}.normalized()};
  const float angles_deg[] = {0.0f, 1.0f, 45.0f, 90.0f, 135.0f, 179.0f, 179.99f, 180.0f, 250.0f};
  for (const Vec3& axis : axes) {
    for (float angle_deg : angles_deg) {
      const Quat q = Quat::from_axis_angle(axis, angle_deg * kRadPerDeg);
      const Mat3 R = rotation_matrix(q);
      // q and -q are the same rotation: bit-identical matrix (negation is exact).
      const Mat3 R_neg = rotation_matrix(-q);
      for (int i = 0; i < Mat3::kDim; ++i) {
        for (int j = 0; j < Mat3::kDim; ++j) EXPECT_EQ(R.m[i][j], R_neg.m[i][j]);
      }
      const Quat back = quat_from_rotation_matrix(R);
      EXPECT_GE(back.w, 0.0f);
      EXPECT_NEAR(back.norm(), 1.0f, kTol);
      expect_same_rotation(back, q);
      expect_mat_near(rotation_matrix(back), R);
    }
  }
}

TEST(Attitude, ShepperdHandlesHalfTurns) {
  // Seed's q0 = sqrt(1 + trace)/2 is 0 here and its q1..q3 divide by it.
  const Vec3 axes[] = {kX, kY, kZ, Vec3{1, 1, 0}.normalized(), Vec3{1, 1, 1}.normalized()};
  for (const Vec3& axis : axes) {
    const Quat q = Quat::from_axis_angle(axis, kPi_rad);
    const Quat back = quat_from_rotation_matrix(rotation_matrix(q));
    expect_same_rotation(back, Quat{0.0f, axis.x, axis.y, axis.z});
  }
  // Exact half turn about x: R = diag(1, -1, -1) -> q = (0, 1, 0, 0).
  const Quat qx = quat_from_rotation_matrix(rows({1, 0, 0}, {0, -1, 0}, {0, 0, -1}));
  EXPECT_NEAR(qx.w, 0.0f, kTol);
  EXPECT_NEAR(std::fabs(qx.x), 1.0f, kTol);
  EXPECT_NEAR(qx.y, 0.0f, kTol);
  EXPECT_NEAR(qx.z, 0.0f, kTol);
}

// --- Euler angles ------------------------------------------------------------

TEST(Attitude, SeedMatrixAIsTransposeOfR) {
  for_each_grid_attitude([](const Euler213& e) {
    const Mat3 A = seed_matrix_A(e);
    expect_mat_near(A, rotation_matrix(quat_from_euler213(e)).transposed());
    // A maps world to device: world Up in device axes is A * (0,0,1).
    const Quat q = quat_from_euler213(e);
    expect_vec_near(A * kZ, q.rotate_inverse(kZ));
  });
}

TEST(Attitude, SeedPrintedFactorsDoNotMultiplyToA) {
  // Slip 2: the printed R_psi, R_theta, R_phi (as transcribed below).
  const Euler213 e{0.3f, -0.5f, 1.1f};
  const float cps = std::cos(e.yaw_rad), sps = std::sin(e.yaw_rad);
  const float cth = std::cos(e.pitch_rad), sth = std::sin(e.pitch_rad);
  const float cph = std::cos(e.roll_rad), sph = std::sin(e.roll_rad);
  const Mat3 printed_R_psi = rows({cps, -sps, 0}, {sps, cps, 0}, {0, 0, 1});
  const Mat3 printed_R_theta = rows({cth, 0, -sth}, {0, 1, 0}, {sth, 0, cth});
  const Mat3 printed_R_phi = rows({1, 0, 0}, {0, cph, -sph}, {0, sph, cph});
  const Mat3 A = seed_matrix_A(e);
  EXPECT_GT(max_abs_diff(printed_R_phi * printed_R_theta * printed_R_psi, A), 0.1f);
  // What the a_ij really are: frame rotations C_y(phi) C_x(theta) C_z(psi).
  const Mat3 C_psi = rows({cps, sps, 0}, {-sps, cps, 0}, {0, 0, 1});
  const Mat3 C_theta = rows({1, 0, 0}, {0, cth, sth}, {0, -sth, cth});
  const Mat3 C_phi = rows({cph, 0, -sph}, {0, 1, 0}, {sph, 0, cph});
  expect_mat_near(C_phi * C_theta * C_psi, A);
}

TEST(Attitude, SeedExplicitQuaternionIsYawPitchRollProduct) {
  for_each_grid_attitude([](const Euler213& e) {
    expect_same_rotation(quat_from_euler213(e), seed_explicit_qA(e));
  });
  // Slip 4: the order the seed writes, q_phi q_theta q_psi, is a different rotation.
  const Euler213 e{0.3f, -0.5f, 1.1f};
  const Quat q_psi = Quat::from_axis_angle(kZ, e.yaw_rad);
  const Quat q_theta = Quat::from_axis_angle(kX, e.pitch_rad);
  const Quat q_phi = Quat::from_axis_angle(kY, e.roll_rad);
  EXPECT_GT(angle_between(q_phi * q_theta * q_psi, seed_explicit_qA(e)), 0.1f);
  expect_same_rotation(q_psi * q_theta * q_phi, seed_explicit_qA(e));
}

TEST(Attitude, EulerQuatEulerRoundTrip) {
  for_each_grid_attitude([](const Euler213& e) {
    const Quat q = quat_from_euler213(e);
    EXPECT_GE(q.w, 0.0f);
    EXPECT_NEAR(q.norm(), 1.0f, kTol);
    const Euler213 back = euler213_from_quat(q);
    EXPECT_NEAR(angle_diff_rad(back.yaw_rad, e.yaw_rad), 0.0f, kAngleTol_rad);
    EXPECT_NEAR(back.pitch_rad, e.pitch_rad, kAngleTol_rad);
    EXPECT_NEAR(angle_diff_rad(back.roll_rad, e.roll_rad), 0.0f, kAngleTol_rad);
    // -q gives the same angles; the seed's quaternion formulas agree.
    const Euler213 from_neg = euler213_from_quat(-q);
    EXPECT_NEAR(angle_diff_rad(from_neg.yaw_rad, e.yaw_rad), 0.0f, kAngleTol_rad);
    const Euler213 seed = seed_euler_from_q(q);
    EXPECT_NEAR(angle_diff_rad(seed.yaw_rad, back.yaw_rad), 0.0f, kAngleTol_rad);
    EXPECT_NEAR(seed.pitch_rad, back.pitch_rad, kAngleTol_rad);
    EXPECT_NEAR(angle_diff_rad(seed.roll_rad, back.roll_rad), 0.0f, kAngleTol_rad);
    // From the seed's matrix A directly.
    const Euler213 from_A = euler213_from_matrix(seed_matrix_A(e));
    EXPECT_NEAR(angle_diff_rad(from_A.yaw_rad, e.yaw_rad), 0.0f, kAngleTol_rad);
    EXPECT_NEAR(from_A.pitch_rad, e.pitch_rad, kAngleTol_rad);
    EXPECT_NEAR(angle_diff_rad(from_A.roll_rad, e.roll_rad), 0.0f, kAngleTol_rad);
  });
}

TEST(Attitude, EulerAnglesHandChecked) {
  // Top raised by 30 deg: pitch +30 deg, nothing else.
  const Euler213 e = euler213_from_quat(Quat::from_axis_angle(kX, 30.0f * kRadPerDeg));
  EXPECT_NEAR(e.pitch_rad, 30.0f * kRadPerDeg, kAngleTol_rad);
  EXPECT_NEAR(e.yaw_rad, 0.0f, kAngleTol_rad);
  EXPECT_NEAR(e.roll_rad, 0.0f, kAngleTol_rad);
  // Seed a23 = sin(theta), a22 = cos(theta) cos(psi) at theta = 30, psi = 60 deg.
  const Mat3 A = seed_matrix_A(euler_deg(60, 30, 0));
  EXPECT_NEAR(A.m[1][2], 0.5f, kTol);
  EXPECT_NEAR(A.m[1][1], 0.4330127f, kTol);  // sqrt(3)/2 * 1/2
}

// --- Gravity and linear acceleration ----------------------------------------

TEST(Attitude, GravityInDeviceFrame) {
  // Flat on a table, screen up.
  expect_vec_near(gravity_in_device(Quat::identity(), kG), Vec3{0, 0, kG});
  // Portrait upright (top up, screen facing the user): pitch +90 deg.
  expect_vec_near(gravity_in_device(quat_from_euler213(euler_deg(0, 90, 0)), kG), Vec3{0, kG, 0});
  // Landscape with the right edge up: roll -90 deg.
  expect_vec_near(gravity_in_device(quat_from_euler213(euler_deg(0, 0, -90)), kG), Vec3{kG, 0, 0});
  // Screen down.
  expect_vec_near(gravity_in_device(Quat::from_axis_angle(kY, kPi_rad)), Vec3{0, 0, -kG});
}

TEST(Attitude, GravityIsThirdColumnOfANotBottomRow) {
  const Euler213 e{0.3f, -0.5f, 1.1f};
  const Mat3 A = seed_matrix_A(e);
  const Vec3 g = gravity_in_device(quat_from_euler213(e), 1.0f);
  expect_vec_near(g, A.col(2));  // (a13, a23, a33) = (-cos th sin ph, sin th, cos th cos ph)
  EXPECT_GT((g - A.row(2)).norm(), 0.1f);  // slip 5
  // Gravity does not depend on yaw; the seed's bottom row does.
  const Euler213 turned{e.yaw_rad + 1.0f, e.pitch_rad, e.roll_rad};
  expect_vec_near(gravity_in_device(quat_from_euler213(turned), 1.0f), g);
}

TEST(Attitude, LinearAccelerationZeroAtRest) {
  for_each_grid_attitude([](const Euler213& e) {
    const Quat q = quat_from_euler213(e);
    const Vec3 at_rest = gravity_in_device(q, kG);
    constexpr float kAccelTol_mps2 = 1e-5f * kStandardGravity_mps2;
    expect_vec_near(linear_accel_device(q, at_rest, kG), Vec3{}, kAccelTol_mps2);
    expect_vec_near(linear_accel_world(q, at_rest, kG), Vec3{}, kAccelTol_mps2);
  });
}

TEST(Attitude, LinearAccelerationWorldFrame) {
  // Flat, yaw +90 deg (device x points North), pushed 1 m/s^2 along device x.
  const Quat q = quat_from_euler213(euler_deg(90, 0, 0));
  const Vec3 accel_mps2{1.0f, 0.0f, kG};
  expect_vec_near(linear_accel_device(q, accel_mps2, kG), Vec3{1, 0, 0});
  expect_vec_near(linear_accel_world(q, accel_mps2, kG), Vec3{0, 1, 0});
}

// --- Android orientation --------------------------------------------------

TEST(Attitude, AndroidAzimuthClockwiseFromNorth) {
  // Flat, top pointing East: a -90 deg (clockwise seen from above) yaw.
  const AndroidOrientation east = android_orientation(quat_from_euler213(euler_deg(-90, 0, 0)));
  EXPECT_NEAR(east.azimuth_deg, 90.0f, kTol * kDegPerRad);
  EXPECT_NEAR(east.pitch_deg, 0.0f, kTol * kDegPerRad);
  EXPECT_NEAR(east.roll_deg, 0.0f, kTol * kDegPerRad);
  EXPECT_NEAR(android_orientation(Quat::identity()).azimuth_deg, 0.0f, kTol * kDegPerRad);
  EXPECT_NEAR(android_orientation(quat_from_euler213(euler_deg(90, 0, 0))).azimuth_deg, 270.0f,
              kTol * kDegPerRad);
  EXPECT_NEAR(android_orientation(quat_from_euler213(euler_deg(180, 0, 0))).azimuth_deg, 180.0f,
              kTol * kDegPerRad);
  // Just west of North: wraps to just below 360, never negative.
  const float az = android_orientation(quat_from_euler213(euler_deg(1e-3f, 0, 0))).azimuth_deg;
  EXPECT_GE(az, 0.0f);
  EXPECT_LT(az, 360.0f);
}

TEST(Attitude, AndroidPitchAndRollSigns) {
  // Top tilted up by 30 deg -> Android pitch -30 deg.
  const AndroidOrientation up = android_orientation(quat_from_euler213(euler_deg(0, 30, 0)));
  EXPECT_NEAR(up.pitch_deg, -30.0f, kTol * kDegPerRad);
  EXPECT_NEAR(up.roll_deg, 0.0f, kTol * kDegPerRad);
  // Right edge down by 20 deg (right-handed about device y) -> roll +20 deg.
  const AndroidOrientation rolled = android_orientation(quat_from_euler213(euler_deg(0, 0, 20)));
  EXPECT_NEAR(rolled.roll_deg, 20.0f, kTol * kDegPerRad);
  EXPECT_NEAR(rolled.pitch_deg, 0.0f, kTol * kDegPerRad);
  // Matrix and quaternion overloads agree.
  const Quat q = quat_from_euler213(euler_deg(40, -20, 15));
  const AndroidOrientation from_q = android_orientation(q);
  const AndroidOrientation from_R = android_orientation(rotation_matrix(q));
  EXPECT_FLOAT_EQ(from_q.azimuth_deg, from_R.azimuth_deg);
  EXPECT_NEAR(from_q.azimuth_deg, 320.0f, kTol * kDegPerRad);  // -yaw: pitch/roll keep y heading
}

// --- Rotation vectors ------------------------------------------------------

TEST(Attitude, RotationVector) {
  const Quat qz = Quat::from_axis_angle(kZ, kHalfPi_rad);
  expect_vec_near(rotation_vector(qz), Vec3{0, 0, kHalfPi_rad});
  expect_vec_near(rotation_vector(-qz), Vec3{0, 0, kHalfPi_rad});
  expect_vec_near(rotation_vector(Quat::identity()), Vec3{});
  // 270 deg about +z is 90 deg about -z: angle stays in [0, pi].
  expect_vec_near(rotation_vector(Quat::from_axis_angle(kZ, 3.0f * kHalfPi_rad)),
                  Vec3{0, 0, -kHalfPi_rad});
  EXPECT_NEAR(rotation_vector(Quat::from_axis_angle(kX, kPi_rad)).norm(), kPi_rad, kTol);
  // Round trip with Quat::from_rotation_vector, including a tiny angle.
  const Vec3 rvs[] = {Vec3{0.3f, -1.2f, 0.8f}, Vec3{1e-8f, -2e-8f, 3e-8f}, Vec3{0, 3.0f, 0}};
  for (const Vec3& rv : rvs) expect_vec_near(rotation_vector(Quat::from_rotation_vector(rv)), rv);
  // Small but not tiny angle: acos(w) would lose ~2.5% here (w rounds to
  // 1 - 1 ulp); atan2(|v|, w) keeps full relative precision.
  const Vec3 small_rv_rad{1e-3f, 0.0f, 0.0f};
  constexpr float kSmallAngleTol_rad = 1e-8f;
  expect_vec_near(rotation_vector(Quat::from_rotation_vector(small_rv_rad)), small_rv_rad,
                  kSmallAngleTol_rad);
}

TEST(Attitude, AndroidRotationVector) {
  const Quat qz = Quat::from_axis_angle(kZ, kHalfPi_rad);
  const float sin45 = std::sqrt(0.5f);
  expect_vec_near(android_rotation_vector(qz), Vec3{0, 0, sin45});
  expect_vec_near(android_rotation_vector(-qz), Vec3{0, 0, sin45});
  // Android reconstructs w = +sqrt(1 - |v|^2): that must give back the rotation.
  const Quat q = quat_from_euler213(euler_deg(130, -40, 75));
  const Vec3 v = android_rotation_vector(q);
  const Quat rebuilt{std::sqrt(1.0f - v.norm_sq()), v.x, v.y, v.z};
  expect_same_rotation(rebuilt, q);
}

// --- Barometric altitude -----------------------------------------------------

// Reference values: python3, (1 - (p / p0) ** 0.190284) * 145366.45 in double.
constexpr float kAltitudeTol_ft = 0.01f;

TEST(Altitude, StandardPressureIsZero) {
  EXPECT_NEAR(pressure_altitude_ft(kStandardSeaLevelPressure_hpa), 0.0f, 1e-3f);
  EXPECT_NEAR(pressure_altitude_m(1013.25f), 0.0f, 1e-3f);
  EXPECT_FLOAT_EQ(AltitudeSettings{}.reference_pressure_hpa, 1013.25f);
}

TEST(Altitude, HandComputedValues) {
  EXPECT_NEAR(pressure_altitude_ft(900.0f), 3241.774395f, kAltitudeTol_ft);
  EXPECT_NEAR(pressure_altitude_m(900.0f), 988.092836f, kAltitudeTol_ft * kMetresPerFoot);
  EXPECT_NEAR(pressure_altitude_ft(500.0f), 18281.180841f, kAltitudeTol_ft);
  // Above standard pressure the altitude is negative.
  EXPECT_NEAR(pressure_altitude_ft(1100.0f), -2290.118213f, kAltitudeTol_ft);
  for (float p_hpa : {300.0f, 700.0f, 1013.25f, 1050.0f}) {
    EXPECT_FLOAT_EQ(pressure_altitude_m(p_hpa), pressure_altitude_ft(p_hpa) * 0.3048f);
  }
}

TEST(Altitude, ReferencePressureIsSettable) {
  AltitudeSettings settings;
  settings.reference_pressure_hpa = 1000.0f;
  EXPECT_NEAR(pressure_altitude_ft(900.0f, settings), 2885.347720f, kAltitudeTol_ft);
  EXPECT_NEAR(pressure_altitude_ft(900.0f, 1000.0f), 2885.347720f, kAltitudeTol_ft);
  EXPECT_NEAR(pressure_altitude_m(900.0f, settings), 2885.347720f * 0.3048f,
              kAltitudeTol_ft * kMetresPerFoot);
  settings.reference_pressure_hpa = 950.0f;
  EXPECT_NEAR(pressure_altitude_ft(950.0f, settings), 0.0f, 1e-3f);
  // The seed's literal 1013.2 puts standard pressure 1.365 ft below zero.
  EXPECT_NEAR(pressure_altitude_ft(1013.25f, 1013.2f), -1.365f, kAltitudeTol_ft);
}

TEST(Altitude, NonPositivePressureIsNaN) {
  EXPECT_TRUE(std::isnan(pressure_altitude_ft(0.0f)));
  EXPECT_TRUE(std::isnan(pressure_altitude_ft(-5.0f)));
  EXPECT_TRUE(std::isnan(pressure_altitude_ft(std::nanf(""))));
  EXPECT_TRUE(std::isnan(pressure_altitude_ft(900.0f, 0.0f)));
  EXPECT_TRUE(std::isnan(pressure_altitude_m(-1.0f)));
}

}  // namespace
}  // namespace kinema
