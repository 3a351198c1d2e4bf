// The per-sample approximations stay within the error bounds their comments
// promise, over their whole domain.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/fast_math.hpp"

namespace {

constexpr int kSteps = 20001;
constexpr float kAtan2MaxErr_rad = 1e-5f;
constexpr float kAsinMaxErr_rad = 7e-5f;

TEST(FastMath, Atan2MatchesLibmInEveryQuadrant) {
  float worst = 0.0f;
  for (int i = 0; i < kSteps; ++i) {
    const float a = -3.14159f + 6.28318f * static_cast<float>(i) / (kSteps - 1);
    for (const float r : {1e-3f, 1.0f, 50.0f}) {
      const float y = r * std::sin(a), x = r * std::cos(a);
      worst = std::fmax(worst, std::fabs(kinema::fast::atan2(y, x) - std::atan2(y, x)));
    }
  }
  EXPECT_LT(worst, kAtan2MaxErr_rad);
  EXPECT_EQ(kinema::fast::atan2(0.0f, 0.0f), 0.0f);
  EXPECT_NEAR(kinema::fast::atan2(0.0f, -1.0f), 3.14159265f, kAtan2MaxErr_rad);
}

TEST(FastMath, AsinMatchesLibmOnMinusOneToOne) {
  float worst = 0.0f;
  for (int i = 0; i < kSteps; ++i) {
    const float x = -1.0f + 2.0f * static_cast<float>(i) / (kSteps - 1);
    worst = std::fmax(worst, std::fabs(kinema::fast::asin(x) - std::asin(x)));
  }
  EXPECT_LT(worst, kAsinMaxErr_rad);
  EXPECT_NEAR(kinema::fast::asin(1.5f), 1.5707963f, kAsinMaxErr_rad);  // clamped, not NaN
}

TEST(FastMath, CosOverAHalfTurnMatchesLibmToAFewUlps) {
  double worst = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    const float x = -3.14159265f + 6.2831853f * static_cast<float>(i) / (kSteps - 1);
    worst = std::fmax(worst, std::fabs(kinema::fast::cos_half_turn(x) - std::cos(static_cast<double>(x))));
  }
  EXPECT_LT(worst, 4e-7);
}

TEST(FastMath, TanInTheFirstQuadrantHasASmallRelativeError) {
  // The pre-warped Butterworth cut-off: from a 30 s filter at 500 Hz to near Nyquist.
  double worst_rel = 0.0;
  for (int i = 1; i < kSteps; ++i) {
    const float x = 1.5607963f * static_cast<float>(i) / (kSteps - 1);
    const double ref = std::tan(static_cast<double>(x));
    worst_rel = std::fmax(worst_rel, std::fabs(kinema::fast::tan_first_quadrant(x) - ref) / ref);
  }
  EXPECT_LT(worst_rel, 1e-6);
  EXPECT_NEAR(kinema::fast::tan_first_quadrant(1e-4f), 1e-4f, 1e-11f);
}

TEST(FastMath, RenormalizePullsANearlyUnitQuaternionBack) {
  const kinema::Quat q{0.5f * 1.001f, 0.5f * 1.001f, 0.5f * 1.001f, 0.5f * 1.001f};
  const kinema::Quat r = kinema::fast::renormalize(q);
  EXPECT_NEAR(r.norm(), 1.0f, 1e-5f);
  EXPECT_NEAR(r.w, 0.5f, 1e-5f);
}

}  // namespace
