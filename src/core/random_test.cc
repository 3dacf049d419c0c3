// Tests of the reproducible random numbers (core/random.h).
#include "quadlab/core/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace quadlab {
namespace {

TEST(McRandom, SplitMix64MatchesTheReferenceSequence) {
  // Reference: Vigna's splitmix64.c with state 0 yields 0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4,
  // 0x06C45D188009454F as its first outputs; our splitmix64(x) is one step from state x.
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64(0x9E3779B97F4A7C15ULL), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(splitmix64(2 * 0x9E3779B97F4A7C15ULL), 0x06C45D188009454FULL);
}

TEST(McRandom, StreamSeedsDependOnEveryArgument) {
  const std::uint64_t a = stream_seed(1, 2, 3);
  EXPECT_EQ(a, splitmix64(splitmix64(splitmix64(1) ^ 2) ^ 3));
  EXPECT_NE(a, stream_seed(2, 2, 3));
  EXPECT_NE(a, stream_seed(1, 3, 3));
  EXPECT_NE(a, stream_seed(1, 2, 4));
  EXPECT_NE(stream_seed(0, 1, 0), stream_seed(0, 0, 1));
}

TEST(McRandom, EngineIsTheStandardMt19937_64) {
  // The C++ standard fixes the 10000th output of a default-seeded mt19937_64 ([rand.predef]); Rng
  // seeds the same engine with one value, so its first uniform is that engine's first output.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ULL);
  std::mt19937_64 ref(12345);
  Rng r(12345);
  EXPECT_EQ(r.uniform01(), static_cast<double>(ref() >> 11) * 0x1.0p-53);
}

TEST(McRandom, PortableLogAgreesWithStdLog) {
  // Tolerance 3e-16 relative (≈ 1.5 ulp): the series truncation is below 1e-19 and the rest is a
  // handful of rounded operations.
  Rng r(7);
  for (int i = 0; i < 200000; ++i) {
    const double x = std::ldexp(0.5 + 0.5 * r.uniform01(), static_cast<int>(r.uniform(-1000, 1000)));
    const double ref = std::log(x);
    EXPECT_NEAR(portable_log(x), ref, 3e-16 * std::max(1.0, std::abs(ref))) << x;
  }
  for (double x : {1.0, 2.0, 0.5, 1e-300, 0.7071067811865476, 1.4142135623730951, 0.999999999999})
    EXPECT_NEAR(portable_log(x), std::log(x), 3e-16 * std::max(1.0, std::abs(std::log(x)))) << x;
  EXPECT_EQ(portable_log(1.0), 0.0);
  EXPECT_TRUE(std::isinf(portable_log(0.0)));
  EXPECT_TRUE(std::isnan(portable_log(-1.0)));
}

TEST(McRandom, UniformStaysInItsInterval) {
  Rng r(3);
  double lo = 1, hi = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1 - 1e-3);
}

TEST(McRandom, NormalHasUnitMomentsAndFollowsThePolarMethod) {
  // Moments of 400000 samples: the standard errors are 1/√n = 0.0016 (mean), √(2/n) = 0.0022
  // (variance), √(6/n) = 0.0039 (skewness); tolerances are 5 standard errors.
  Rng r(11);
  const int n = 400000;
  double s1 = 0, s2 = 0, s3 = 0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = r.normal();
    s1 += z;
    s2 += z * z;
    s3 += z * z * z;
    beyond2 += std::abs(z) > 2.0;
  }
  EXPECT_NEAR(s1 / n, 0.0, 0.008);
  EXPECT_NEAR(s2 / n, 1.0, 0.011);
  EXPECT_NEAR(s3 / n, 0.0, 0.02);
  // P(|Z| > 2) = 0.0455003; binomial standard error √(p(1−p)/n) = 3.3e-4.
  EXPECT_NEAR(static_cast<double>(beyond2) / n, 0.0455003, 5 * 3.3e-4);

  // Independent implementation of the polar method from the same engine (std::log): equal to
  // within the logarithm's rounding.
  std::mt19937_64 e(99);
  Rng q(99);
  const auto u = [&] { return static_cast<double>(e() >> 11) * 0x1.0p-53; };
  for (int i = 0; i < 1000; ++i) {
    double a, b, s;
    do {
      a = 2 * u() - 1;
      b = 2 * u() - 1;
      s = a * a + b * b;
    } while (s >= 1 || s == 0);
    const double f = std::sqrt(-2 * std::log(s) / s);
    EXPECT_NEAR(q.normal(), a * f, 1e-14);
    EXPECT_NEAR(q.normal(), b * f, 1e-14);
  }
}

TEST(McRandom, SameSeedSameSequence) {
  Rng a(5), b(5), c(6);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differs = differs || x != c.normal();
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace quadlab
