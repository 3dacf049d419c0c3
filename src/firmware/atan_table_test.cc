// Host checks of the fixed-point table arctangent of the control step (embedded/quadlab_embedded/
// fast_math.h, atan_table.h) and of the accelerometer angle built on it (mpu6050.h), against the
// double std::atan / std::atan2 of libm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "quadlab_embedded/mpu6050.h"

namespace qe = quadlab::embedded;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kQ = 262144.0;  // units per degree

double atan_deg_of_q26(std::uint32_t zq) { return std::atan(zq / 67108864.0) * kDeg; }

}  // namespace

// The committed table is the one the generator describes: every node is atan(i/1024) in units of
// 2^-18° rounded to nearest (a node off by one unit would show as a difference of 1).
TEST(AtanTable, NodesAreTheRoundedArctangent) {
  for (std::uint16_t i = 0; i <= qe::kAtanTableIntervals + 1; ++i) {
    const double exact = std::atan(i / 1024.0) * kDeg * kQ;
    ASSERT_LE(std::abs(static_cast<double>(qe::atan_table_node(i)) - exact), 0.5) << i;
  }
  EXPECT_EQ(qe::atan_table_node(0), 0u);
  EXPECT_EQ(qe::atan_table_node(1024), static_cast<std::uint32_t>(45 * 262144));  // atan 1 = 45°
}

// Stated bound 8.3e-6°: linear interpolation between exact nodes ≤ h²/8·max|atan''| =
// 2^-20/8 · (3√3/8) rad = 4.44e-6°, plus the rounding of the two nodes (≤ 2^-19° = 1.91e-6°,
// weights summing to 1) and of the interpolated step (≤ 1.91e-6°). Every 7th argument of the
// 2^26 + 1 (each interval is hit at ≈ 9,400 points) and the centre of every interval, where the
// interpolation error peaks.
TEST(AtanTable, InterpolationWithinStatedBound) {
  double worst = 0.0;
  const auto check = [&](std::uint32_t zq) {
    const double err = std::abs(qe::atan_q18(zq) / kQ - atan_deg_of_q26(zq));
    if (err > worst) worst = err;
  };
  for (std::uint32_t zq = 0; zq <= (1u << 26); zq += 7) check(zq);
  for (std::uint32_t i = 0; i < 1024; ++i) check((i << 16) + 0x8000u);
  check(1u << 26);
  EXPECT_LT(worst, 8.3e-6);
  EXPECT_GT(worst, 4.0e-6);  // the interpolation error is really there: the grid reaches it
  EXPECT_EQ(qe::atan_q18(0), 0);
  EXPECT_EQ(qe::atan_q18(1u << 26), 45 * 262144);
}

// unit_to_q26 is ⌊z·2^26⌋ exactly (z·2^26 is exact in double) for every kind of float in
// [0, 1 + 2^-10]: zero, subnormals, powers of two, 1, and random values of every exponent.
TEST(AtanTable, FixedPointArgumentIsTheTruncatedProduct) {
  const auto expected = [](float z) { return static_cast<std::uint32_t>(std::floor(static_cast<double>(z) * 67108864.0)); };
  for (float z : {0.0f, 1e-40f, 1.4e-45f, 1.0f / 67108864.0f, 1.0f / 134217728.0f, 0.125f,
                  0.12499999f, 0.5f, 0.99999994f, 1.0f, 1.0f + 1.0f / 1024.0f}) {
    EXPECT_EQ(qe::unit_to_q26(z), expected(z)) << z;
  }
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::uint32_t> bits(0u, 0x3F800000u);  // every float in [0, 1]
  for (int k = 0; k < 2000000; ++k) {
    const float z = qe::float_from_bits(bits(rng));
    ASSERT_EQ(qe::unit_to_q26(z), expected(z)) << z;
  }
}

// The accelerometer angle in fixed point against the exact angle of the raw counts (double
// atan2 of −a_x and √(a_y² + a_z²)). Stated bound 1.4e-5°: 8.3e-6° (table) + 0.85e-6°
// (truncation of z to 2^-26) + 4.3e-6° (the float ratio: the 31-bit a_y² + a_z² rounded to
// float, its √ and the division each rounded once, relative 1.5e-7 of z, times
// dθ/d(ln z) = z/(1 + z²) ≤ 1/2 rad). Every angle from −90° to 90° in 0.005° steps with and
// without lateral tilt, and uniformly random int16 triples (every octant and magnitude).
TEST(AccelPitchQ18, WithinStatedBoundOnADenseSweepAndRandomReadings) {
  double worst = 0.0;
  const auto check = [&](const qe::mpu6050::RawSample& s) {
    const double ax = s.accel[0], ay = s.accel[1], az = s.accel[2];
    const double n = std::sqrt(ay * ay + az * az);
    const double exact = (ax == 0.0 && n == 0.0) ? 0.0 : std::atan2(-ax, n) * kDeg;
    const double err = std::abs(qe::mpu6050::accel_pitch_q18(s) / kQ - exact);
    if (err > worst) worst = err;
  };
  for (int i = -18000; i <= 18000; ++i) {
    const double th = 0.005 * i / kDeg;
    for (double lat : {0.0, 0.3}) {
      qe::mpu6050::RawSample s{};
      s.accel[0] = static_cast<std::int16_t>(std::lround(-std::sin(th) * 16384.0));
      s.accel[1] = static_cast<std::int16_t>(std::lround(lat * 16384.0));
      s.accel[2] = static_cast<std::int16_t>(std::lround(std::cos(th) * 16384.0));
      check(s);
    }
  }
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> raw(-32768, 32767);
  for (int k = 0; k < 1000000; ++k) {
    qe::mpu6050::RawSample s{};
    for (auto& a : s.accel) a = static_cast<std::int16_t>(raw(rng));
    check(s);
  }
  EXPECT_LT(worst, 1.4e-5);
}

TEST(AccelPitchQ18, SpecialReadings) {
  qe::mpu6050::RawSample s{};
  EXPECT_EQ(qe::mpu6050::accel_pitch_q18(s), 0);  // no reading at all
  s.accel[2] = 16384;
  EXPECT_EQ(qe::mpu6050::accel_pitch_q18(s), 0);  // level
  s.accel[0] = -16384;
  EXPECT_EQ(qe::mpu6050::accel_pitch_q18(s), 45 * 262144);  // a_x = −a_z: exactly 45°
  s.accel[2] = 0;
  EXPECT_EQ(qe::mpu6050::accel_pitch_q18(s), 90 * 262144);  // nose up, on gravity alone
  s.accel[0] = 16384;
  EXPECT_EQ(qe::mpu6050::accel_pitch_q18(s), -90 * 262144);
  s.accel[0] = -32768;  // the extreme counts (squares 2^30, sum 2^31)
  s.accel[1] = -32768;
  s.accel[2] = -32768;
  EXPECT_NEAR(qe::mpu6050::accel_pitch_q18(s) / kQ, std::atan(1.0 / std::sqrt(2.0)) * kDeg, 1.4e-5);
}
