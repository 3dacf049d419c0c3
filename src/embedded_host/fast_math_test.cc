// Host checks of embedded/quadlab_embedded/fast_math.h against the double std::atan2.
#include "quadlab_embedded/fast_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace qe = quadlab::embedded;

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;
}

// Stated bound: ≤ 2e-5° in float (polynomial error 6.2e-6° plus float32 rounding of a result
// ≤ 180°: a few ulp of 1.5e-5° at 180°, about 2e-6° at 25°). The grid covers every octant and
// the reduction boundary at 22.5°.
TEST(FastAtan2, WithinStatedBoundOnADenseCircle) {
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double a = -std::numbers::pi + 2.0 * std::numbers::pi * (i + 0.5) / 200000.0;
    for (const double radius : {1e-3, 1.0, 16384.0}) {
      const float y = static_cast<float>(radius * std::sin(a));
      const float x = static_cast<float>(radius * std::cos(a));
      const double exact = std::atan2(static_cast<double>(y), static_cast<double>(x)) * kDeg;
      worst = std::max(worst, std::abs(qe::atan2_deg(y, x) - exact));
    }
  }
  EXPECT_LT(worst, 2e-5);
}

TEST(FastAtan2, SpecialValuesAndSymmetry) {
  EXPECT_EQ(qe::atan2_deg(0.0f, 0.0f), 0.0f);
  EXPECT_EQ(qe::atan2_deg(0.0f, 5.0f), 0.0f);
  EXPECT_NEAR(qe::atan2_deg(1.0f, 0.0f), 90.0, 1e-5);
  EXPECT_NEAR(qe::atan2_deg(-1.0f, 0.0f), -90.0, 1e-5);
  EXPECT_NEAR(qe::atan2_deg(0.0f, -1.0f), 180.0, 1e-5);
  EXPECT_NEAR(qe::atan2_deg(1.0f, 1.0f), 45.0, 1e-5);
  for (float y : {0.1f, 0.4f, 0.7f, 3.0f}) {
    EXPECT_EQ(qe::atan2_deg(-y, 1.0f), -qe::atan2_deg(y, 1.0f)) << y;
  }
}

TEST(FastAtan2, BitHelpersRoundTrip) {
  for (float v : {0.0f, -0.0f, 1.5f, -3.25e-7f, 16384.0f}) {
    EXPECT_EQ(qe::float_from_bits(qe::float_bits(v)), v);
  }
  EXPECT_EQ(qe::float_bits(-0.0f), 0x80000000u);
}
