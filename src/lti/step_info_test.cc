#include "quadlab/lti/step_info.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "quadlab/core/error.h"
#include "quadlab/lti/c2d.h"
#include "quadlab/lti/response.h"

namespace quadlab::lti {
namespace {

StateSpace second_order(double wn, double zeta) {
  Matrix A(2, 2);
  A << 0, 1, -wn * wn, -2 * zeta * wn;
  Matrix B(2, 1);
  B << 0, wn * wn;
  Matrix C(1, 2);
  C << 1, 0;
  return StateSpace(A, B, C, Matrix::Zero(1, 1));
}

// SISO companion (controllable canonical) form of num(s)/den(s), coefficients highest power
// first, deg num ≤ deg den.
StateSpace tf2ss(std::vector<double> num, std::vector<double> den) {
  const double a0 = den.front();
  for (double& v : den) v /= a0;
  for (double& v : num) v /= a0;
  const int n = static_cast<int>(den.size()) - 1;
  num.insert(num.begin(), den.size() - num.size(), 0.0);
  const double d = num.front();
  Matrix A = Matrix::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) A(i, i + 1) = 1.0;
  Matrix C(1, n);
  for (int j = 0; j < n; ++j) {
    A(n - 1, j) = -den[n - j];
    C(0, j) = num[n - j] - d * den[n - j];
  }
  Matrix B = Matrix::Zero(n, 1);
  B(n - 1, 0) = 1.0;
  return StateSpace(A, B, C, Matrix::Constant(1, 1, d));
}

TEST(StepInfo, ThesisRigClosedLoopNumbers) {
  // Thesis 000 / SPEC.md: rise 0.159160 s, settling 0.246086 s, overshoot 1.0000 %,
  // peak 1.010000 at 0.345390 s, delay 0.094525 s. Required agreement: ≤ 1e-5 relative.
  const auto r = step_info(second_order(std::sqrt(260.51213), 26.66667 / (2 * std::sqrt(260.51213))));
  ASSERT_TRUE(r.rise_time_s && r.settling_time_s && r.overshoot_percent && r.peak_time_s);
  EXPECT_NEAR(*r.rise_time_s / 0.159160, 1.0, 1e-5);
  EXPECT_NEAR(*r.settling_time_s / 0.246086, 1.0, 1e-5);
  EXPECT_NEAR(*r.overshoot_percent / 1.0000, 1.0, 1e-4);  // printed to 5 digits
  EXPECT_NEAR(*r.peak_time_s / 0.345390, 1.0, 1e-5);
  EXPECT_NEAR(*r.peak / 1.010000, 1.0, 1e-6);
  EXPECT_NEAR(*r.delay_time_s / 0.094525, 1.0, 1e-5);
  EXPECT_DOUBLE_EQ(r.y_initial, 0.0);
  EXPECT_NEAR(r.y_final, 1.0, 1e-12);
  EXPECT_EQ(*r.undershoot_percent, 0.0);
  EXPECT_NEAR(*r.settling_max, 1.01, 1e-6);
}

TEST(StepInfo, SecondOrderAnalyticPeakTimeAndOvershoot) {
  // Peak time π/ωd, overshoot 100·exp(−πζ/√(1−ζ²)), 0–100 % rise (π − acos ζ)/ωd.
  // Tolerance 1e-9 relative: crossings and extrema are root-found on the exact response.
  for (double zeta : {0.05, 0.2, 0.5, 0.7071, 0.9}) {
    for (double wn : {0.3, 5.0, 120.0}) {
      const auto r = step_info(second_order(wn, zeta));
      const double wd = wn * std::sqrt(1 - zeta * zeta);
      const double os = 100 * std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
      ASSERT_TRUE(r.peak_time_s && r.rise_time_0to100_s) << zeta << " " << wn;
      EXPECT_NEAR(*r.peak_time_s * wd / std::numbers::pi, 1.0, 1e-9) << zeta << " " << wn;
      EXPECT_NEAR(*r.overshoot_percent / os, 1.0, 1e-9) << zeta << " " << wn;
      EXPECT_NEAR(*r.peak, 1 + os / 100, 1e-9);
      EXPECT_NEAR(*r.rise_time_0to100_s * wd / (std::numbers::pi - std::acos(zeta)), 1.0, 1e-9);
    }
  }
}

TEST(StepInfo, FirstOrderLagClosedForms) {
  // 2/(0.5 s + 1): rise τ ln 9, delay τ ln 2, settling τ ln 50; never reaches yf; peak asymptotic.
  const double tau = 0.5;
  const StateSpace lag(Matrix::Constant(1, 1, -1 / tau), Matrix::Constant(1, 1, 2 / tau),
                       Matrix::Ones(1, 1), Matrix::Zero(1, 1));
  const auto r = step_info(lag);
  EXPECT_NEAR(*r.rise_time_s, tau * std::log(9.0), 1e-10);
  EXPECT_NEAR(*r.delay_time_s, tau * std::log(2.0), 1e-10);
  EXPECT_NEAR(*r.settling_time_s, tau * std::log(50.0), 1e-10);
  EXPECT_FALSE(r.rise_time_0to100_s);
  EXPECT_EQ(*r.overshoot_percent, 0.0);
  EXPECT_NEAR(*r.peak, 2.0, 1e-12);
  EXPECT_FALSE(r.peak_time_s);
  EXPECT_NEAR(*r.settling_min, 1.8, 1e-10);  // the 90 % point
  EXPECT_NEAR(*r.settling_max, 2.0, 1e-15);  // the limit yf, approached as t → ∞
  // Custom band and rise limits: 5 % band → τ ln 20; 5–95 % → τ ln 19.
  const auto c = step_info(lag, 0, 0, {.settling_band = 0.05, .rise_low = 0.05, .rise_high = 0.95});
  EXPECT_NEAR(*c.settling_time_s, tau * std::log(20.0), 1e-10);
  EXPECT_NEAR(*c.rise_time_s, tau * std::log(19.0), 1e-10);
}

// The same metrics from a very fine sampled response (linear interpolation, error O(dt²)).
StepInfo dense_data_info(const StateSpace& sys, double tf, double dt) {
  const auto resp = step(sys, 0, TimeGridOptions{.t_final_s = tf, .dt_s = dt});
  DataStepInfoOptions o;
  o.y_initial = 0.0;
  o.y_final = sys.D()(0, 0) - (sys.C() * sys.A().partialPivLu().solve(sys.B()))(0, 0);
  return step_info(resp.t, resp.y.row(0).transpose(), o);
}

TEST(StepInfo, NegativeStepResponsePythonControl337) {
  // (3.32 s² − 162.8)/(s⁴ + 24.56 s³ + 186.5 s² + 457.8 s + 116.2): final value −1.401; the
  // python-control bug crashed with an IndexError.
  const auto sys = tf2ss({3.32, 0, -162.8}, {1, 24.56, 186.5, 457.8, 116.2});
  const auto r = step_info(sys);
  EXPECT_NEAR(r.y_final, -162.8 / 116.2, 1e-12);
  ASSERT_TRUE(r.rise_time_s && r.settling_time_s);
  EXPECT_GT(*r.rise_time_s, 0.0);
  // It first moves up (undershoot), then approaches −1.401 from above without overshoot: the peak
  // |y| = |yf| is asymptotic and has no time.
  EXPECT_GT(*r.undershoot_percent, 0.0);
  EXPECT_EQ(*r.overshoot_percent, 0.0);
  EXPECT_NEAR(*r.peak, 162.8 / 116.2, 1e-12);
  EXPECT_FALSE(r.peak_time_s);
  EXPECT_FALSE(r.rise_time_0to100_s);
  EXPECT_LE(*r.settling_min, *r.settling_max);
  EXPECT_LT(*r.settling_max, 0.0);
  // Independent path: linear interpolation on a 1e-4 s grid; agreement to 1e-5 s / 1e-4 %.
  const auto d = dense_data_info(sys, 40.0, 1e-4);
  EXPECT_NEAR(*r.rise_time_s, *d.rise_time_s, 1e-5);
  EXPECT_NEAR(*r.settling_time_s, *d.settling_time_s, 1e-5);
  EXPECT_NEAR(*r.overshoot_percent, *d.overshoot_percent, 1e-4);
  EXPECT_NEAR(*r.undershoot_percent, *d.undershoot_percent, 1e-4);
  // Approached asymptotically: the limit, independent of the horizon (the dense record, 40 s,
  // is within 2e-5 of it).
  EXPECT_NEAR(*r.settling_min, r.y_final, 1e-15);
  EXPECT_NEAR(*d.settling_min, r.y_final, 2e-5);
}

TEST(StepInfo, FeedthroughMeasuresFromValueBeforeStepPythonControl554) {
  // Biproper system with y(0+) = D = 0.386: overshoot is relative to y0 = 0 (before the step),
  // ≈ 18.27 % (python-control reported 29.7 % by using y(0+)).
  const auto sys = tf2ss({0.6287, 37.74, 774.4, 5797, 7515}, {1.629, 45.74, 788.4, 5809, 7515});
  const auto r = step_info(sys);
  EXPECT_DOUBLE_EQ(r.y_initial, 0.0);
  EXPECT_NEAR(r.y_final, 1.0, 1e-12);
  ASSERT_TRUE(r.overshoot_percent);
  EXPECT_GT(*r.overshoot_percent, 18.26);
  EXPECT_LT(*r.overshoot_percent, 18.40);
  EXPECT_EQ(*r.undershoot_percent, 0.0);
  const auto d = dense_data_info(sys, 3.0, 1e-5);
  EXPECT_NEAR(*r.overshoot_percent, *d.overshoot_percent, 1e-4);
  EXPECT_NEAR(*r.peak_time_s, *d.peak_time_s, 1e-5);
  EXPECT_NEAR(*r.rise_time_s, *d.rise_time_s, 1e-6);
}

TEST(StepInfo, IntegratingSystemGivesNullsWithReasonPythonControl564) {
  const auto r = step_info(tf2ss({1}, {1, 1, 0}));
  EXPECT_FALSE(r.rise_time_s);
  EXPECT_FALSE(r.settling_time_s);
  EXPECT_FALSE(r.overshoot_percent);
  EXPECT_FALSE(r.peak);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("integrating"), std::string::npos);
}

TEST(StepInfo, AsymptoticPeakDoesNotDependOnHorizonPythonControl591) {
  // (−0.9 s + 1)/(s + 1): starts at −0.9, approaches 1 from below: Peak = 1 with no time.
  const auto g2 = step_info(tf2ss({-0.9, 1}, {1, 1}));
  EXPECT_NEAR(*g2.peak, 1.0, 1e-12);
  EXPECT_FALSE(g2.peak_time_s);
  EXPECT_NEAR(*g2.undershoot_percent, 90.0, 1e-9);
  // (−s + 1)/(s + 1): |y(0+)| = 1 equals the asymptote: the peak is at t = 0.
  const auto g1 = step_info(tf2ss({-1, 1}, {1, 1}));
  EXPECT_NEAR(*g1.peak, 1.0, 1e-12);
  ASSERT_TRUE(g1.peak_time_s);
  EXPECT_EQ(*g1.peak_time_s, 0.0);
  EXPECT_NEAR(*g1.undershoot_percent, 100.0, 1e-9);
}

TEST(StepInfo, UnstableSystemGivesNullsWithReason) {
  const StateSpace u(Matrix::Constant(1, 1, 2.0), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                     Matrix::Zero(1, 1));
  const auto r = step_info(u);
  EXPECT_FALSE(r.settling_time_s);
  EXPECT_FALSE(r.notes.empty());
}

TEST(StepInfo, DiscreteSystemFromItsSamples) {
  const auto wn = std::sqrt(260.51213);
  const auto d = c2d(second_order(wn, 26.66667 / (2 * wn)), 1e-3, Discretization::kZoh);
  const auto r = step_info(d);
  // ZOH samples the continuous step response exactly: overshoot within the peak's sampling
  // error, times within one sample.
  EXPECT_NEAR(*r.overshoot_percent, 1.0, 1e-3);
  EXPECT_NEAR(*r.peak_time_s, 0.345390, 1e-3);
  EXPECT_NEAR(*r.settling_time_s, 0.246086, 1e-3);
  EXPECT_NEAR(*r.rise_time_s, 0.159160, 1e-4);
}

TEST(StepInfo, MimoChannelSelectionAndRangeChecks) {
  Matrix A(2, 2);
  A << -1, 0, 0, -4;
  const auto s = StateSpace::full_state(A, Matrix::Identity(2, 2));
  const auto r = step_info(s, 1, 1);
  EXPECT_NEAR(r.y_final, 0.25, 1e-15);
  EXPECT_NEAR(*r.rise_time_s, std::log(9.0) / 4, 1e-10);
  // Input 1 does not reach output 2: no step.
  const auto z = step_info(s, 0, 1);
  EXPECT_FALSE(z.rise_time_s);
  EXPECT_THROW(step_info(s, 2, 0), InputError);
  EXPECT_THROW(step_info(s, 0, 2), InputError);
  EXPECT_THROW(step_info(s, 0, 0, {.settling_band = 0.0}), InputError);
  EXPECT_THROW(step_info(s, 0, 0, {.settling_band = 0.02, .rise_low = 0.9, .rise_high = 0.1}),
               InputError);
}

// ---- sampled data -------------------------------------------------------------------------

TEST(StepInfoData, OffsetNegativeStepWithEstimatedEnds) {
  // y from 5 down to 3 with τ = 0.2 s, 1 ms samples, record 4 s (e^{-20} negligible).
  const Vector t = Vector::LinSpaced(4001, 0.0, 4.0);
  const Vector y = (5.0 - 2.0 * (1.0 - (-t.array() / 0.2).exp())).matrix();
  const auto r = step_info(t, y);
  EXPECT_DOUBLE_EQ(r.y_initial, 5.0);
  EXPECT_NEAR(r.y_final, 3.0, 1e-7);  // mean of the last 10 %: e^{-18}-level residue
  // Linear interpolation on 1 ms: error ≤ dt²·|y''|/(8|y'|) ≈ 1e-6 s.
  EXPECT_NEAR(*r.rise_time_s, 0.2 * std::log(9.0), 2e-6);
  EXPECT_NEAR(*r.settling_time_s, 0.2 * std::log(50.0), 2e-6);
  EXPECT_LT(*r.overshoot_percent, 1e-5);  // yf estimate sits 1e-8 above the last samples
  EXPECT_EQ(*r.undershoot_percent, 0.0);
  EXPECT_LE(*r.settling_max, 3.2 + 1e-7);  // the 90 % crossing itself
  EXPECT_NEAR(*r.settling_min, 3.0, 1e-7);
  EXPECT_NE(r.notes[0].find("y_initial"), std::string::npos);
}

TEST(StepInfoData, NoisyLoggedStepAtSevenSeconds) {
  // The rig's schedule: reference steps 0 → 25° at 7 s. Underdamped response + seeded noise.
  const double wn = 8.0, zeta = 0.3, wd = wn * std::sqrt(1 - zeta * zeta);
  std::mt19937 gen(7);
  std::normal_distribution<double> noise(0.0, 0.05);  // deg
  const Vector t = Vector::LinSpaced(1501, 0.0, 15.0);  // 10 ms, as the firmware
  Vector y(t.size());
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const double tau = t(k) - 7.0;
    const double clean =
        tau < 0 ? 0.0
                : 25.0 * (1 - std::exp(-zeta * wn * tau) *
                                  (std::cos(wd * tau) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * tau)));
    y(k) = 3.0 + clean + noise(gen);  // 3° offset (the rig's torque disturbance)
  }
  DataStepInfoOptions o;
  o.step_time_s = 7.0;
  o.initial_window_s = 2.0;
  const auto r = step_info(t, y, o);
  EXPECT_NEAR(r.y_initial, 3.0, 0.05);
  EXPECT_NEAR(r.y_final, 28.0, 0.05);
  const double os = 100 * std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(*r.overshoot_percent, os, 1.0);  // noise 0.05° on a 25° step; 10 ms peak sampling
  EXPECT_NEAR(*r.peak_time_s, std::numbers::pi / wd, 0.01);
  ASSERT_TRUE(r.settling_time_s);
  EXPECT_GT(*r.settling_time_s, 1.0);
  EXPECT_LT(*r.settling_time_s, 2.0);
}

TEST(StepInfoData, NeverSettlesAndNeverReaches) {
  const Vector t = Vector::LinSpaced(2001, 0.0, 20.0);
  // Sustained oscillation around 1: never settles in the 2 % band.
  const Vector osc = (1.0 - t.array().cos()).matrix();
  DataStepInfoOptions o;
  o.y_initial = 0.0;
  o.y_final = 1.0;
  const auto r = step_info(t, osc, o);
  EXPECT_FALSE(r.settling_time_s);
  EXPECT_TRUE(r.rise_time_s);
  // A response that stops at 80 % of the given final value: rise (90 %) and 0–100 % undefined.
  const Vector part = (0.8 * (1.0 - (-t.array()).exp())).matrix();
  const auto p = step_info(t, part, o);
  EXPECT_FALSE(p.rise_time_s);
  EXPECT_FALSE(p.rise_time_0to100_s);
  EXPECT_FALSE(p.settling_min);
  EXPECT_TRUE(p.delay_time_s);
  EXPECT_FALSE(p.settling_time_s);
  bool mentions = false;
  for (const auto& n : p.notes) mentions |= n.find("never reaches 90 %") != std::string::npos;
  EXPECT_TRUE(mentions);
  // Flat record: no step at all.
  const auto f = step_info(t, Vector::Constant(t.size(), 2.0));
  EXPECT_FALSE(f.rise_time_s);
  EXPECT_FALSE(f.peak);
  EXPECT_NE(f.notes.back().find("no step"), std::string::npos);
}

TEST(StepInfoData, RejectsBadData) {
  const Vector t = Vector::LinSpaced(5, 0, 1);
  EXPECT_THROW(step_info(t, Vector::Zero(4)), InputError);
  Vector tb = t;
  tb(2) = tb(1);
  EXPECT_THROW(step_info(tb, Vector::Zero(5)), InputError);
  Vector yn = Vector::Zero(5);
  yn(1) = std::nan("");
  EXPECT_THROW(step_info(t, yn), InputError);
  EXPECT_THROW(step_info(Vector::Zero(1), Vector::Zero(1)), InputError);
  DataStepInfoOptions o;
  o.step_time_s = 5.0;
  EXPECT_THROW(step_info(t, Vector::Zero(5), o), InputError);
  o = {};
  o.final_window_fraction = 0.0;
  EXPECT_THROW(step_info(t, Vector::Zero(5), o), InputError);
}

}  // namespace
}  // namespace quadlab::lti
