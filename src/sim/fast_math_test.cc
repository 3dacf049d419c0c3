#include "quadlab/sim/fast_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace quadlab::sim {
namespace {

TEST(SincosFast, AgreesWithLibmToAFewUlp) {
  // 2e5 points across |x| < 1e4 plus a dense set near 0 and the quadrant boundaries. Tolerance:
  // 4·eps absolute for |value| ≤ 1 (a 2-ulp polynomial error plus reduction rounding).
  const double tol = 4 * std::numeric_limits<double>::epsilon();
  double worst = 0.0;
  for (int i = -100000; i <= 100000; ++i) {
    for (double x : {i * 0.1, i * 1e-6, i * 1.5707963267948966e-3, std::ldexp(1.0, i % 60 - 50)}) {
      double s, c;
      sincos_fast(x, s, c);
      worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
    }
  }
  EXPECT_LT(worst, tol);
  // Tiny arguments keep relative accuracy: sin(x) = x.
  double s, c;
  sincos_fast(1e-300, s, c);
  EXPECT_EQ(s, 1e-300);
  EXPECT_EQ(c, 1.0);
}

TEST(SincosFast, LargeAndNonFiniteArgumentsFallBack) {
  double s, c;
  sincos_fast(3e7, s, c);
  EXPECT_EQ(s, std::sin(3e7));
  EXPECT_EQ(c, std::cos(3e7));
  sincos_fast(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  sincos_fast(-std::numeric_limits<double>::infinity(), s, c);
  EXPECT_TRUE(std::isnan(s));
}

}  // namespace
}  // namespace quadlab::sim
