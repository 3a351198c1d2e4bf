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

/// sin and cos of x for |x| <= pi/4: Taylor series to x^9 and x^10
/// (truncation below 2e-9, under float's rounding). Set-up code uses these
/// instead of libm, whose general argument reduction (Payne-Hanek, for any
/// float) costs 3.5 KiB of flash on a Cortex-M4F for arguments that never
/// leave the first turn here.
inline void sincos_quarter_turn(float x, float& sin_x, float& cos_x) {
  const float x2 = x * x;
  sin_x = x * (1.0f + x2 * (-1.0f / 6 + x2 * (1.0f / 120 + x2 * (-1.0f / 5040 + x2 * (1.0f / 362880)))));
  cos_x = 1.0f + x2 * (-0.5f + x2 * (1.0f / 24 + x2 * (-1.0f / 720 + x2 * (1.0f / 40320 + x2 * (-1.0f / 3628800)))));
}

/// pi/2 - x and pi - x with the float constants' rounding (4.4e-8) put back
/// (Cody & Waite), so that a small difference keeps its relative precision.
inline float half_pi_minus(float x) { return (kHalfPi - x) + -4.37113883e-8f; }
inline float pi_minus(float x) { return (kPi - x) + -8.74227766e-8f; }

/// cos(x) for |x| <= pi (error a few float ulps): folded onto |x| <= pi/4.
inline float cos_half_turn(float x) {
  const float ax = std::fabs(x);
  float s, c;
  if (ax <= 0.25f * kPi) { sincos_quarter_turn(ax, s, c); return c; }
  if (ax <= 0.75f * kPi) { sincos_quarter_turn(half_pi_minus(ax), s, c); return s; }
  sincos_quarter_turn(pi_minus(ax), s, c);
  return -c;
}

/// tan(x) for 0 <= x < pi/2 (a pre-warped filter cut-off; error a few float
/// ulps): above pi/4, tan x = cos(pi/2 - x) / sin(pi/2 - x).
inline float tan_first_quadrant(float x) {
  float s, c;
  if (x <= 0.25f * kPi) { sincos_quarter_turn(x, s, c); return s / c; }
  sincos_quarter_turn(half_pi_minus(x), s, c);
  return c / s;
}

/// Pulls a nearly unit quaternion back to unit length with one Newton step of
/// 1/sqrt (error O((|q|^2 - 1)^2)); fine after a product of unit quaternions,
/// where |q|^2 - 1 is a few float ulps.
inline Quat renormalize(const Quat& q) {
  const float k = 1.5f - 0.5f * q.norm_sq();
  return {q.w * k, q.x * k, q.y * k, q.z * k};
}

}  // namespace kinema::fast
