// kinema — attitude representations and the quantities derived from them.
//
// One concept: converting the device attitude between quaternion, rotation
// matrix, (2,1,3) Euler angles, rotation vector and Android's orientation
// angles, and deriving gravity / linear acceleration from it. Formulas follow
// the seed document's appendix "Different Representations of Device
// Orientation"; every formula was checked numerically (tests/engine/
// attitude_test.cpp) because several captions in the seed are slips.
//
// Frames (seed, "Device Orientation: World Coordinates and Device
// Coordinates"): device x right, y towards the top of the screen, z out of the
// screen; world x East, y North, z Up (ENU).
//
// The two matrices, named once here and used consistently below:
//   R = rotation_matrix(q): device-to-world, v_world = R * v_device. It is the
//       seed's "R" of "Quaternion <=> Rotation Matrix" and equals q.rotate().
//   A = R^T: world-to-device, v_device = A * v_world. It is the seed's "A"
//       whose elements a_ij are listed in "Euler Angles <=> Rotation Matrix".
//
// Core rules: float, no heap, no exceptions, no iostreams.
#pragma once

#include "engine/mat3.hpp"
#include "engine/quaternion.hpp"
#include "engine/vec3.hpp"

namespace kinema {

/// Standard acceleration of gravity (CGPM 1901), m/s^2.
constexpr float kStandardGravity_mps2 = 9.80665f;

constexpr float kPi_rad = 3.14159265358979323846f;
constexpr float kDegPerRad = 180.0f / kPi_rad;
constexpr float kRadPerDeg = kPi_rad / 180.0f;

// ---------------------------------------------------------------------------
// Quaternion <=> rotation matrix
// ---------------------------------------------------------------------------

/// Device-to-world rotation matrix R of a unit quaternion (seed, "Quaternion
/// <=> Rotation Matrix": R in Z' = q Z q^-1 = [1 0; 0 R] Z). R * v equals
/// q.rotate(v). q is assumed unit; q and -q give the identical matrix.
Mat3 rotation_matrix(const Quat& q);

/// Unit quaternion (w >= 0) of the device-to-world rotation matrix R, the
/// inverse of rotation_matrix(). Uses Shepperd's method (largest of w, x, y, z
/// as pivot) instead of the seed's q0-only formula, which divides by q0 and
/// breaks down for rotations near 180 degrees.
Quat quat_from_rotation_matrix(const Mat3& R_device_to_world);

// ---------------------------------------------------------------------------
// Euler angles, (2,1,3) sequence of the seed
// ---------------------------------------------------------------------------

/// Seed "Euler Angles": starting from device frame == world frame, rotate the
/// device by yaw psi about z (world up), then pitch theta about the new x axis
/// (raises the top of the phone for theta > 0), then roll phi about the new y
/// axis (the phone's long axis). All right-handed, radians.
/// Ranges returned by the conversions: yaw, roll in (-pi, pi], pitch in
/// [-pi/2, pi/2]; at |pitch| == pi/2 (gimbal lock) yaw and roll are coupled.
struct Euler213 {
  float yaw_rad = 0.0f;    ///< psi
  float pitch_rad = 0.0f;  ///< theta
  float roll_rad = 0.0f;   ///< phi
};

/// Seed's A = C_y(phi) C_x(theta) C_z(psi) (world-to-device) built element by
/// element from the seed's a_ij list. Equals rotation_matrix(q)^T.
Mat3 seed_matrix_A(const Euler213& e);

/// Euler angles from the WORLD-TO-DEVICE matrix A (= R^T), using the seed's
/// phi = atan2(-a13, a33), theta = asin(a23), psi = atan2(-a21, a22).
/// Pass rotation_matrix(q).transposed(), not R itself.
Euler213 euler213_from_matrix(const Mat3& A_world_to_device);

/// Euler angles of the device-to-world attitude quaternion.
Euler213 euler213_from_quat(const Quat& q);

/// Device-to-world quaternion q = q_psi * q_theta * q_phi (Hamilton product:
/// the yaw is applied last in the world frame, i.e. it is the first rotation of
/// the moving-axes sequence). The seed writes q_phi . q_theta . q_psi, but its
/// own expanded q_A equals this order; see the slips list in the tests.
Quat quat_from_euler213(const Euler213& e);

// ---------------------------------------------------------------------------
// Rotation vectors
// ---------------------------------------------------------------------------

/// Axis * angle (radians) of the rotation, angle in [0, pi]; q and -q give the
/// same result. Inverse of Quat::from_rotation_vector (up to the 2*pi wrap).
Vec3 rotation_vector(const Quat& q);

/// Android TYPE_ROTATION_VECTOR values[0..2]: the vector part axis*sin(angle/2)
/// of the unit device-to-world quaternion taken with w >= 0 (Android recovers
/// w = +sqrt(1 - x^2 - y^2 - z^2), so that is the sign it implies).
Vec3 android_rotation_vector(const Quat& q);

// ---------------------------------------------------------------------------
// Android orientation angles
// ---------------------------------------------------------------------------

/// Angles as SensorManager.getOrientation() computes them from the
/// device-to-world ENU matrix R, converted to degrees:
///   azimuth = atan2(R[0][1], R[1][1]) in [0, 360): direction of the device
///             +y axis (top of the phone) projected on the horizontal plane,
///             measured CLOCKWISE from North (0 = North, 90 = East); note that
///             this is the opposite sense to the seed's yaw psi (for a
///             flat device azimuth = -psi modulo 360);
///   pitch   = asin(-R[2][1]) in [-90, 90]: negative when the top of the phone
///             is tilted up;
///   roll    = atan2(-R[2][0], R[2][2]) in (-180, 180]: positive for a
///             right-handed turn about the device y axis, i.e. when the right
///             edge goes down (same sense as the seed's roll phi).
struct AndroidOrientation {
  float azimuth_deg = 0.0f;
  float pitch_deg = 0.0f;
  float roll_deg = 0.0f;
};

AndroidOrientation android_orientation(const Mat3& R_device_to_world);
AndroidOrientation android_orientation(const Quat& q);

// ---------------------------------------------------------------------------
// Gravity and linear acceleration
// ---------------------------------------------------------------------------

/// What an ideal accelerometer reads at rest: the support reaction, +g along
/// world Up, expressed in the device frame (q^-1 (0,0,g) q). Flat, screen up:
/// (0, 0, +g). This is the third COLUMN of A (= bottom row of R), not the
/// bottom row of A that the seed's "Rotation Matrix => Gravity" states.
Vec3 gravity_in_device(const Quat& q, float gravity_mps2 = kStandardGravity_mps2);

/// Accelerometer reading minus gravity_in_device(): device-frame acceleration
/// of the device itself; zero at rest.
Vec3 linear_accel_device(const Quat& q, const Vec3& accel_mps2,
                         float gravity_mps2 = kStandardGravity_mps2);

/// Same as linear_accel_device() expressed in the world frame (ENU).
Vec3 linear_accel_world(const Quat& q, const Vec3& accel_mps2,
                        float gravity_mps2 = kStandardGravity_mps2);

}  // namespace kinema
