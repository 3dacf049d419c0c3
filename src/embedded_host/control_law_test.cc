// Host checks of the embedded control step (embedded/quadlab_embedded) in float against an
// independent double implementation of the thesis's equations (App. B, typos fixed), written
// here from the formulas with std::atan / std::sqrt.
#include "quadlab_embedded/control_law.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace qe = quadlab::embedded;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

qe::ControllerParams thesis_params() {
  // The thesis's Ts = 0.3 s, Mp = 1 % gains (SPEC.md), its limits and schedule.
  qe::ControllerParams p{};
  p.sample_time_s = 0.01f;
  p.filter_alpha = 0.98f;
  p.base_us[0] = p.base_us[1] = 1300.0f;
  p.k_angle_us_per_deg[0] = 1.796473f;
  p.k_angle_us_per_deg[1] = -2.084943f;
  p.k_rate_us_per_deg_s[0] = 0.183891f;
  p.k_rate_us_per_deg_s[1] = -0.213420f;
  p.k_ref_us_per_deg[0] = 1.796473f;
  p.k_ref_us_per_deg[1] = -2.084943f;
  p.min_us = 1200.0f;
  p.max_us = 1400.0f;
  p.ticks_per_us = 2.0f;
  const float ends[8] = {7, 15, 25, 30, 40, 45, 55, 60};
  const float vals[8] = {0, 25, 0, 25, 0, 25, 0, 25};
  p.schedule.count = 8;
  for (int i = 0; i < 8; ++i) p.schedule.segments[i] = {ends[i], vals[i]};
  return p;
}

struct RefOut {
  double r, pwm[2], rate, angle;
  bool saturated;
};

// The double reference: the same sequence of equations, no folding, no ticks.
class DoubleLaw {
 public:
  explicit DoubleLaw(const qe::ControllerParams& p) : p_(p) {}
  RefOut step(const qe::mpu6050::RawSample& s) {
    RefOut o{};
    o.rate = s.gyro[1] / 131.0;
    const double ax = s.accel[0] / 16384.0, ay = s.accel[1] / 16384.0, az = s.accel[2] / 16384.0;
    const double acc = std::atan(-ax / std::sqrt(ay * ay + az * az)) * kDeg;
    const double dt = p_.sample_time_s;
    angle_ = p_.filter_alpha * (angle_ + o.rate * dt) + (1.0 - p_.filter_alpha) * acc;
    o.angle = angle_;
    const double t = k_ * dt;
    o.r = p_.schedule.segments[p_.schedule.count - 1].value_deg;
    for (int i = 0; i < p_.schedule.count; ++i) {
      if (t <= p_.schedule.segments[i].end_s + 0.5 * dt) {  // steps: k ≤ round(end/Ts)
        o.r = p_.schedule.segments[i].value_deg;
        break;
      }
    }
    for (int i = 0; i < 2; ++i) {
      double u = p_.base_us[i] - p_.k_angle_us_per_deg[i] * angle_ -
                 p_.k_rate_us_per_deg_s[i] * o.rate + p_.k_ref_us_per_deg[i] * o.r -
                 p_.k_int_us_per_deg_s[i] * z_;
      if (u < p_.min_us || u > p_.max_us) o.saturated = true;
      o.pwm[i] = std::clamp<double>(u, p_.min_us, p_.max_us);
    }
    if ((p_.k_int_us_per_deg_s[0] != 0 || p_.k_int_us_per_deg_s[1] != 0) && !o.saturated) {
      z_ += dt * (o.r - angle_);
    }
    ++k_;
    return o;
  }

 private:
  qe::ControllerParams p_;
  double angle_ = 0.0, z_ = 0.0;
  long k_ = 0;
};

qe::mpu6050::RawSample sample_at(double theta_deg, double rate_deg_s, double lateral_g = 0.0) {
  qe::mpu6050::RawSample s{};
  const double th = theta_deg / kDeg;
  s.accel[0] = static_cast<int16_t>(std::lround(-std::sin(th) * 16384.0));
  s.accel[1] = static_cast<int16_t>(std::lround(lateral_g * 16384.0));
  s.accel[2] = static_cast<int16_t>(std::lround(std::cos(th) * 16384.0));
  s.gyro[0] = 0;
  s.gyro[1] = static_cast<int16_t>(std::lround(rate_deg_s * 131.0));
  return s;
}

}  // namespace

TEST(Mpu6050, ConversionsUseTheDatasheetScales) {
  EXPECT_FLOAT_EQ(qe::mpu6050::accel_g(16384), 1.0f);
  EXPECT_FLOAT_EQ(qe::mpu6050::accel_m_s2(-16384), -9.80665f);
  EXPECT_FLOAT_EQ(qe::mpu6050::gyro_deg_s(131), 1.0f);
  EXPECT_NEAR(qe::mpu6050::gyro_rad_s(131 * 180), std::numbers::pi, 1e-6);
  EXPECT_EQ(qe::mpu6050::from_be(0xFF, 0xFE), -2);
  EXPECT_EQ(qe::mpu6050::from_be(0x40, 0x00), 16384);
}

TEST(Mpu6050, PitchFromGravityMatchesTheThesisFormula) {
  for (double th : {-60.0, -25.0, -1.0, 0.0, 0.3, 12.0, 25.0, 44.0, 70.0}) {
    for (double lat : {0.0, 0.1}) {
      const auto s = sample_at(th, 0.0, lat);
      const double ax = s.accel[0], ay = s.accel[1], az = s.accel[2];
      const double exact = std::atan(-ax / std::sqrt(ay * ay + az * az)) * kDeg;
      // table arctangent bound (8.3e-6°, src/firmware/atan_table_test.cc) + float rounding of the
      // √ argument and the ratio (relative ≈ 1.2e-7 → ≈ 3e-6° at 25°): 2e-5 leaves margin.
      EXPECT_NEAR(qe::mpu6050::accel_pitch_deg(s), exact, 2e-5) << th << " " << lat;
    }
  }
}

// The integer-input path (exact integer squares, octant chosen on them, table arctangent) over raw
// readings:
// a dense sweep of the angle with and without lateral tilt and uniformly random int16 triples.
TEST(Mpu6050, PitchFromRawCountsOnADenseGridAndRandomReadings) {
  double worst = 0.0;
  const auto check = [&](const qe::mpu6050::RawSample& s) {
    const double ax = s.accel[0], ay = s.accel[1], az = s.accel[2];
    const double n = std::sqrt(ay * ay + az * az);
    const double exact = (ax == 0.0 && n == 0.0) ? 0.0 : std::atan2(-ax, n) * kDeg;
    worst = std::max(worst, std::abs(qe::mpu6050::accel_pitch_deg(s) - exact));
  };
  for (int i = -8999; i <= 8999; ++i) {
    for (double lat : {0.0, 0.3}) check(sample_at(0.01 * i, 0.0, lat));
  }
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> raw(-32768, 32767);
  for (int i = 0; i < 200000; ++i) {
    qe::mpu6050::RawSample s{};
    for (auto& a : s.accel) a = static_cast<int16_t>(raw(rng));
    check(s);
  }
  // table arctangent bound (8.3e-6°) + float rounding of the √ argument and ratio (≈ 3e-6°)
  EXPECT_LT(worst, 2e-5);
  EXPECT_EQ(qe::mpu6050::accel_pitch_deg(qe::mpu6050::RawSample{}), 0.0f);
}

TEST(ComplementaryFilter, IsTheThesisRecursion) {
  qe::ComplementaryFilter f;
  f.reset(0.98f, 0.01f);
  double ref = 0.0;
  for (int k = 0; k < 300; ++k) {
    const float rate = static_cast<float>(10.0 * std::sin(0.05 * k));
    const float acc = static_cast<float>(5.0 + std::cos(0.03 * k));
    ref = 0.98 * (ref + rate * 0.01) + 0.02 * acc;
    EXPECT_NEAR(f.update(rate, acc), ref, 1e-5);
  }
  // The folded update (raw gyro counts, accelerometer angle pre-weighted by 1 − α) is the same
  // recursion within float rounding.
  qe::ComplementaryFilter g;
  g.reset(0.98f, 0.01f);
  ref = 0.0;
  for (int k = 0; k < 300; ++k) {
    const int16_t raw = static_cast<int16_t>(1310.0 * std::sin(0.05 * k));
    ref = 0.98 * (ref + raw / 131.0 * 0.01) + 0.02 * 3.0;
    EXPECT_NEAR(g.update_scaled(raw, g.one_minus_alpha() * 3.0f), ref, 1e-5);
  }
}

TEST(ReferenceSchedule, HoldsEachValueUpToItsEndAndTheLastAfterwards) {
  const auto p = thesis_params();
  qe::ScheduleCursor c;
  c.reset(&p.schedule, p.sample_time_s);
  bool changed = false;
  EXPECT_EQ(c.at_step(0, &changed), 0.0f);
  EXPECT_EQ(c.at_step(700, &changed), 0.0f);  // t = 7.00 s: still 0 (0 ≤ t ≤ 7)
  EXPECT_FALSE(changed);
  EXPECT_EQ(c.at_step(701, &changed), 25.0f);  // 7 < t ≤ 15
  EXPECT_TRUE(changed);
  EXPECT_EQ(c.at_step(1500, &changed), 25.0f);
  EXPECT_EQ(c.at_step(1501, &changed), 0.0f);
  EXPECT_EQ(c.at_step(6000, &changed), 25.0f);
  EXPECT_EQ(c.at_step(9000, &changed), 25.0f);  // after 60 s the last value holds
  EXPECT_EQ(qe::schedule_value_at(p.schedule, 7.0f), 0.0f);
  EXPECT_EQ(qe::schedule_value_at(p.schedule, 7.01f), 25.0f);
  EXPECT_EQ(qe::schedule_value_at(p.schedule, 100.0f), 25.0f);
}

// Drives the float law and the double law with the same sensor sequence (a swinging rig with
// lateral tilt, through all schedule changes, into both saturation limits) and compares every
// output. Tolerances: the angle is a recursion of ≈ 25° values in float (ulp 1.9e-6°) whose
// rounding errors decay with α = 0.98, i.e. accumulate at most ≈ 50 ulp ≈ 1e-4°, plus the fast
// atan2 error (2e-5°, weight 1 at DC); the PWM is K (≤ 2.1 µs/°) times that plus the float ulp of
// 1300 µs in ticks (1.2e-4 µs): 5e-4 µs.
TEST(RigController, FloatLawMatchesTheDoubleReference) {
  const auto p = thesis_params();
  qe::RigController c;
  c.reset(&p);
  DoubleLaw ref(p);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  int saturated_steps = 0;
  for (int k = 0; k < 6100; ++k) {
    const double t = 0.01 * k;
    const double th = 20.0 * std::sin(0.7 * t) + 8.0 * noise(rng);
    const double rate = 150.0 * std::cos(1.3 * t) + 30.0 * noise(rng);
    const auto s = sample_at(th, rate, 0.05 * noise(rng));
    qe::StepOutput o{};
    c.step(s, &o);
    const RefOut e = ref.step(s);
    ASSERT_EQ(o.reference_deg, e.r) << "k = " << k;
    ASSERT_NEAR(o.rate_deg_s(), e.rate, 1e-5);
    ASSERT_NEAR(o.angle_deg, e.angle, 1.2e-4) << "k = " << k;
    for (int i = 0; i < 2; ++i) {
      ASSERT_NEAR(o.pwm_us(static_cast<uint8_t>(i), p.ticks_per_us), e.pwm[i], 5e-4) << "k = " << k;
      // the pulse is the PWM rounded to 0.5 µs ticks, and never outside the limits
      const double ticks = e.pwm[i] * 2.0;
      ASSERT_LE(std::abs(o.pulse_ticks[i] - ticks), 0.5 + 1e-3) << "k = " << k;
      ASSERT_GE(o.pulse_ticks[i], 2400);
      ASSERT_LE(o.pulse_ticks[i], 2800);
    }
    ASSERT_EQ(o.saturated, e.saturated) << "k = " << k;
    saturated_steps += o.saturated;
  }
  EXPECT_GT(saturated_steps, 100);  // the scenario does exercise the limits
  EXPECT_LT(saturated_steps, 6000);
}

// Gain rows proportional to float precision (every design on this rig's input matrix): the law
// takes the shared-row path (motor 2's feedback = ρ × motor 4's), with the same tolerance as above
// plus the ratio's rounding (1e-6 relative of ≤ 200 µs: 2e-4 µs).
TEST(RigController, SharedRowLawMatchesTheDoubleReference) {
  auto p = thesis_params();
  const float rho = -1.16057599f;
  p.k_angle_us_per_deg[1] = rho * p.k_angle_us_per_deg[0];
  p.k_rate_us_per_deg_s[1] = rho * p.k_rate_us_per_deg_s[0];
  p.k_ref_us_per_deg[1] = rho * p.k_ref_us_per_deg[0];
  p.k_int_us_per_deg_s[0] = -0.5f;
  p.k_int_us_per_deg_s[1] = rho * -0.5f;
  qe::RigController c;
  c.reset(&p);
  DoubleLaw ref(p);
  int saturated_steps = 0;
  for (int k = 0; k < 6100; ++k) {
    const double t = 0.01 * k;
    const auto s = sample_at(30.0 * std::sin(0.5 * t), 120.0 * std::cos(1.1 * t), 0.02);
    qe::StepOutput o{};
    c.step(s, &o);
    const RefOut e = ref.step(s);
    for (int i = 0; i < 2; ++i) {
      ASSERT_NEAR(o.pwm_us(static_cast<uint8_t>(i), p.ticks_per_us), e.pwm[i], 1e-3) << "k = " << k;
    }
    ASSERT_EQ(o.saturated, e.saturated) << "k = " << k;
    saturated_steps += o.saturated;
  }
  EXPECT_GT(saturated_steps, 100);
  EXPECT_LT(saturated_steps, 6000);
}

TEST(RigController, IntegratorRemovesAConstantOffsetAndStopsWhenSaturated) {
  auto p = thesis_params();
  // −Ki·z (the LQI sign): z = ∫(r − θ) > 0 below the reference must raise motor 4, lower motor 2.
  p.k_int_us_per_deg_s[0] = -2.0f;
  p.k_int_us_per_deg_s[1] = 2.0f;
  qe::RigController c;
  c.reset(&p);
  DoubleLaw ref(p);
  for (int k = 0; k < 1200; ++k) {
    const auto s = sample_at(k < 600 ? -3.0 : 60.0, 0.0);  // 60° saturates motor 4 at its minimum
    qe::StepOutput o{};
    c.step(s, &o);
    const RefOut e = ref.step(s);
    ASSERT_NEAR(o.pwm_us(0, 2.0f), e.pwm[0], 2e-3) << k;
    ASSERT_NEAR(o.pwm_us(1, 2.0f), e.pwm[1], 2e-3) << k;
  }
  const float z = c.integral_deg_s();
  qe::StepOutput o{};
  c.step(sample_at(60.0, 0.0), &o);
  EXPECT_TRUE(o.saturated);
  EXPECT_EQ(c.integral_deg_s(), z);  // conditional integration: frozen while saturated
}

TEST(RigController, PulseRoundingAtTheLimitsIsExact) {
  auto p = thesis_params();
  qe::RigController c;
  c.reset(&p);
  qe::StepOutput o{};
  c.step(sample_at(0.0, 0.0), &o);
  EXPECT_EQ(o.pulse_ticks[0], 2600);
  EXPECT_EQ(o.pulse_ticks[1], 2600);
  EXPECT_EQ(o.pwm_us(0, 2.0f), 1300.0f);
  EXPECT_FALSE(o.saturated);
}
