// The shared settings check: what can be a rate, a pressure or a length.
#include "engine/positive_finite.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace kinema {
namespace {

TEST(PositiveFinite, TakesAnyValueAboveZeroUpToTheLargestFloat) {
  EXPECT_TRUE(positive_finite(1.0f));
  EXPECT_TRUE(positive_finite(1013.25f));
  EXPECT_TRUE(positive_finite(std::numeric_limits<float>::denorm_min()));
  EXPECT_TRUE(positive_finite(std::numeric_limits<float>::max()));
}

TEST(PositiveFinite, RefusesZeroNegativeInfiniteAndNaN) {
  EXPECT_FALSE(positive_finite(0.0f));
  EXPECT_FALSE(positive_finite(-0.0f));
  EXPECT_FALSE(positive_finite(-1.0f));
  EXPECT_FALSE(positive_finite(std::numeric_limits<float>::infinity()));
  EXPECT_FALSE(positive_finite(-std::numeric_limits<float>::infinity()));
  EXPECT_FALSE(positive_finite(std::numeric_limits<float>::quiet_NaN()));
}

}  // namespace
}  // namespace kinema
