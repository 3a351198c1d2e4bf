// kinema — cheap approximations for the per-sample path, each with a bound on
// its error that tests/engine/fast_math_test.cpp checks. They replace libm
// calls where a correction gain makes the last digits irrelevant.
#pragma once
#include <cmath>

#include "engine/quaternion.hpp"

namespace kinema::fast {

constexpr float kPi = 3.14159265358979f;
constexpr float kHalfPi = 0.5f * kPi;

/// atan(x) for |x| <= 1: odd polynomial of degree 11 (max error 2e-6 rad in
/// exact arithmetic, about 1e-5 rad with float rounding).
inline float atan_unit(float x) {
  const float x2 = x * x;
  return x * (0.99997726f + x2 * (-0.33262347f + x2 * (0.19354346f +
              x2 * (-0.11643287f + x2 * (0.05265332f + x2 * -0.01172120f)))));
}

/// atan2(y, x) over all quadrants (max error 1e-5 rad); (0, 0) gives 0.
inline float atan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  if (ax == 0.0f && ay == 0.0f) return 0.0f;
  const bool steep = ay > ax;
  float a = steep ? kHalfPi - atan_unit(ax / ay) : atan_unit(ay / ax);
  if (x < 0.0f) a = kPi - a;
  return y < 0.0f ? -a : a;
}

/// asin(x) for |x| <= 1 (Abramowitz & Stegun 4.4.45, max error 6.8e-5 rad).
inline float asin(float x) {
  const float ax = std::fabs(x) > 1.0f ? 1.0f : std::fabs(x);
  const float r = kHalfPi - std::sqrt(1.0f - ax) *
                                (1.5707288f + ax * (-0.2121144f + ax * (0.0742610f + ax * -0.0187293f)));
  return x < 0.0f ? -r : r;
}

/// Pulls a nearly unit quaternion back to unit length with one Newton step of
/// 1/sqrt (error O((|q|^2 - 1)^2)); fine after a product of unit quaternions,
/// where |q|^2 - 1 is a few float ulps.
inline Quat renormalize(const Quat& q) {
  const float k = 1.5f - 0.5f * q.norm_sq();
  return {q.w * k, q.x * k, q.y * k, q.z * k};
}

}  // namespace kinema::fast
