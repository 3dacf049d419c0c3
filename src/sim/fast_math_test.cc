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

#ifdef QUADLAB_SIM_VECTOR_TRIG
// Every lane of sincos_fast_lanes must equal sincos_fast of that lane bit for bit, whether all
// lanes are small (the reduction skipped), some need the reduction, or some fall back to libm.
template <class VD>
void expect_lanes_equal_scalar(const VD& x) {
  constexpr int kN = sizeof(VD) / sizeof(double);
  VD s, c;
  sincos_fast_lanes(x, s, c);
  for (int l = 0; l < kN; ++l) {
    double s1, c1;
    sincos_fast(x[l], s1, c1);
    if (std::isnan(s1)) {
      EXPECT_TRUE(std::isnan(s[l]) && std::isnan(c[l])) << "x " << x[l];
    } else {
      EXPECT_EQ(s[l], s1) << "lane " << l << " x " << x[l];
      EXPECT_EQ(c[l], c1) << "lane " << l << " x " << x[l];
    }
  }
}

TEST(SincosFast, LanesEqualScalarBitForBit) {
  typedef double v2d __attribute__((vector_size(16)));
  typedef double v4d __attribute__((vector_size(32)));
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = -20000; i <= 20000; ++i) {
    const double a = i * 1e-4, b = i * 7.3e-3, c = i * 1.5707963267948966e-3, d = i * 0.61;
    expect_lanes_equal_scalar(v2d{a, -0.5 * a});        // both small
    expect_lanes_equal_scalar(v2d{a, b});               // mixed
    expect_lanes_equal_scalar(v4d{a, b, c, d});         // mixed, up to |x| = 1.2e4
    expect_lanes_equal_scalar(v4d{0.3 * a, -a, 0.7 * a, a});
  }
  expect_lanes_equal_scalar(v4d{0.1, 3e7, nan, -inf});  // libm fallback lanes
  expect_lanes_equal_scalar(v2d{-0.0, 0.7853981633974483});
  expect_lanes_equal_scalar(v2d{0.7853981633974484, -1e-300});
}
#endif

}  // namespace
}  // namespace quadlab::sim
