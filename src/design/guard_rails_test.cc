// Tests of the numerical guard rails (design/guard_rails.h): each warning is triggered by a case
// built for it, with its value checked against an analytic one where there is one, and a sound
// design triggers none.
#include "quadlab/design/guard_rails.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "quadlab/core/error.h"
#include "quadlab/design/lqr.h"

namespace quadlab::design {
namespace {

// Rotation generator plus damping: A = [−σ 1; −1 −σ] per block (eigenvalues −σ ± j).
Matrix oscillators(Eigen::Index blocks, double sigma) {
  Matrix A = Matrix::Zero(2 * blocks, 2 * blocks);
  for (Eigen::Index k = 0; k < blocks; ++k) {
    A(2 * k, 2 * k) = A(2 * k + 1, 2 * k + 1) = -sigma;
    A(2 * k, 2 * k + 1) = 1.0;
    A(2 * k + 1, 2 * k) = -1.0;
  }
  return A;
}

TEST(GuardRails, CodesHaveStableNames) {
  EXPECT_EQ(to_string(GuardRailCode::kNearlyUncontrollable), "nearly_uncontrollable");
  EXPECT_EQ(to_string(GuardRailCode::kRiccatiIllConditioned), "riccati_ill_conditioned");
  EXPECT_EQ(to_string(GuardRailCode::kTustinNearNyquist), "tustin_near_nyquist");
  EXPECT_EQ(to_string(GuardRailCode::kSampleTimeTooSlow), "sample_time_too_slow");
  EXPECT_EQ(to_string(GuardRailCode::kSaturationInLinearSpec), "saturation_in_linear_spec");
}

TEST(GuardRails, NearlyUncontrollablePlantWarns) {
  // Two modes 1e-9 apart driven by the same input: controllable in theory, but the
  // controllability matrix [1 −1; 1 −1−δ] (scaled) has σ_min/σ_max ≈ δ/4.
  Matrix A = Matrix::Zero(2, 2), B = Matrix::Ones(2, 1);
  A(0, 0) = -1.0;
  A(1, 1) = -1.0 - 1e-9;
  const auto w = check_controllability(A, B);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].code, GuardRailCode::kNearlyUncontrollable);
  EXPECT_LT(w[0].value, 1e-9);
  EXPECT_GT(w[0].value, 1e-11);
  EXPECT_EQ(w[0].threshold, 1e-8);
  EXPECT_NE(w[0].message.find("nearly uncontrollable"), std::string::npos) << w[0].message;
  // An exactly uncontrollable pair warns too (ratio at rounding level).
  Matrix B0 = Matrix::Zero(2, 1);
  B0(0, 0) = 1.0;
  A(1, 1) = -2.0;
  const auto w0 = check_controllability(A, B0);
  ASSERT_EQ(w0.size(), 1u);
  EXPECT_LT(w0[0].value, 1e-15);
}

TEST(GuardRails, ControllabilityRatioIsIndependentOfTimeAndInputUnits) {
  Matrix A(2, 2), B(2, 1);
  A << 0, 1, -2, -0.3;
  B << 0, 1;
  GuardRailOptions o;
  o.min_controllability_ratio = 1.0;  // always warns, so the value can be read
  const double v = check_controllability(A, B, o).at(0).value;
  // Time in ms instead of s (A/1000) and input in mN instead of N (B·1000): same ratio.
  EXPECT_NEAR(check_controllability(A / 1000.0, B * 1000.0, o).at(0).value, v, 1e-12 * v);
}

TEST(GuardRails, RiccatiConditionOfRotationWithTinyWeightIsAnalytic) {
  // A = [0 1; −1 0] (σ = 0), B = R = I, Q = qI: X = √q·I, A_cl = A − √q·I, Ω normal with
  // ‖Ω⁻¹‖ = 1/(2√q), ‖A‖ = 1, so κ = (q + 2√q + q)/(2√q·√q) = 1 + 1/√q.
  const double q = 1e-18, x = 1e-9;
  const Matrix A = oscillators(1, 0.0), B = Matrix::Identity(2, 2), R = Matrix::Identity(2, 2);
  const Matrix Q = q * Matrix::Identity(2, 2), X = x * Matrix::Identity(2, 2);
  const double kappa = riccati_condition_estimate(A, B, Q, R, Matrix(0, 0), X);
  EXPECT_NEAR(kappa, 1.0 + 1e9, 1e-6 * 1e9);
  const auto w = check_riccati(A, B, Q, R, Matrix(0, 0), X);
  ASSERT_EQ(w.size(), 1u);  // the residual is tiny: only the condition warns
  EXPECT_EQ(w[0].code, GuardRailCode::kRiccatiIllConditioned);
  EXPECT_NEAR(w[0].value, kappa, 1e-12 * kappa);
  EXPECT_EQ(w[0].threshold, 1e8);
  EXPECT_NE(w[0].message.find("ill-conditioned"), std::string::npos) << w[0].message;
  // Same analytic value for six such blocks (n = 12: the power-iteration path).
  const Eigen::Index n = 12;
  const double k12 = riccati_condition_estimate(oscillators(6, 0.0), Matrix::Identity(n, n),
                                                q * Matrix::Identity(n, n), Matrix::Identity(n, n),
                                                Matrix(0, 0), x * Matrix::Identity(n, n));
  EXPECT_NEAR(k12, 1.0 + 1e9, 1e-5 * 1e9);
}

TEST(GuardRails, ConditionEstimatePowerIterationMatchesKroneckerValue) {
  // Random 11-state design (power-iteration path): κ against ‖Ω⁻¹‖ from the Kronecker matrix
  // built here. 1e-4: the iteration stops at a 1e-6 relative change.
  std::mt19937 g(3);
  std::normal_distribution<double> d;
  const Eigen::Index n = 11, m = 3;
  Matrix A(n, n), B(n, m);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) A(i, j) = d(g);
    for (Eigen::Index j = 0; j < m; ++j) B(i, j) = d(g);
  }
  const Matrix Q = Matrix::Identity(n, n), R = Matrix::Identity(m, m);
  const auto r = lqr(A, B, Q, R);
  const Matrix Acl = A - B * r.K;
  // vec(Z) column-major, index i + j·n: (AclᵀZ + Z·Acl)(i, j) = Σₖ Acl(k, i)Z(k, j) + Σₗ Z(i, l)Acl(l, j).
  Matrix Kr = Matrix::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index k = 0; k < n; ++k) {
        Kr(i + j * n, k + j * n) += Acl(k, i);
        Kr(i + j * n, i + k * n) += Acl(k, j);
      }
  const double smin = Eigen::JacobiSVD<Matrix>(Kr).singularValues()(n * n - 1);
  const auto norm2 = [](const Matrix& M) { return Eigen::JacobiSVD<Matrix>(M).singularValues()(0); };
  const double nx = norm2(r.S);
  const double expected =
      (norm2(Q) + 2.0 * norm2(A) * nx + norm2(B * B.transpose()) * nx * nx) / (smin * nx);
  const double kappa = riccati_condition_estimate(A, B, Q, R, Matrix(0, 0), r.S);
  EXPECT_NEAR(kappa, expected, 1e-4 * expected);
  EXPECT_TRUE(check_riccati(A, B, Q, R, Matrix(0, 0), r.S).empty()) << kappa;
}

TEST(GuardRails, InaccurateRiccatiSolutionWarns) {
  Matrix A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const Matrix Q = Matrix::Identity(2, 2), R = Matrix::Identity(1, 1);
  Matrix X(2, 2);
  X << std::sqrt(3.0), 1.0, 1.0, std::sqrt(3.0);  // exact solution
  X(0, 0) += 1e-6;
  const auto w = check_riccati(A, B, Q, R, Matrix(0, 0), X);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].code, GuardRailCode::kRiccatiIllConditioned);
  EXPECT_GT(w[0].value, 1e-10);
  EXPECT_LT(w[0].value, 1e-5);
  EXPECT_EQ(w[0].threshold, 1e-10);
  EXPECT_NE(w[0].message.find("residual"), std::string::npos) << w[0].message;
}

TEST(GuardRails, TustinSampleTimeNearNyquistWarns) {
  ComplexVector p(3);
  p << Complex(-10.0, 10.0), Complex(-10.0, -10.0), Complex(-2.0, 0.0);
  // |p|max = 10√2 rad/s; Ts = 0.1 s: Nyquist π/Ts = 31.4 rad/s, fraction √2/π = 0.450.
  const auto w = check_tustin_sample_time(p, 0.1);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].code, GuardRailCode::kTustinNearNyquist);
  EXPECT_NEAR(w[0].value, std::sqrt(2.0) / std::numbers::pi, 1e-12);
  EXPECT_EQ(w[0].threshold, 0.25);
  EXPECT_NE(w[0].message.find("warping"), std::string::npos) << w[0].message;
  // Beyond the Nyquist frequency: still one warning, saying so.
  const auto beyond = check_tustin_sample_time(p, 0.5);
  ASSERT_EQ(beyond.size(), 1u);
  EXPECT_GT(beyond[0].value, 1.0);
  EXPECT_NE(beyond[0].message.find("beyond the Nyquist"), std::string::npos);
  EXPECT_TRUE(check_tustin_sample_time(p, 0.01).empty());  // fraction 0.045
}

TEST(GuardRails, ControllerSampleTimeTooSlowWarns) {
  ComplexVector p(2);
  p << Complex(-10.0, 0.0), Complex(-1.0, 0.0);
  // Ts = 0.1 s: sampling 2π/0.1 = 62.8 rad/s, 6.28 times the fastest pole's 10 rad/s (< 20).
  const auto w = check_controller_sample_time(p, 0.1);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].code, GuardRailCode::kSampleTimeTooSlow);
  EXPECT_NEAR(w[0].value, 2.0 * std::numbers::pi, 1e-12);
  EXPECT_EQ(w[0].threshold, 20.0);
  EXPECT_NE(w[0].message.find("too slow"), std::string::npos) << w[0].message;
  EXPECT_TRUE(check_controller_sample_time(p, 0.01).empty());  // ratio 62.8
}

TEST(GuardRails, SaturationInAScenarioClaimingALinearSpecWarns) {
  // 12 of 400 samples clipped: fraction 0.03, above the default limit 0 (any clipping).
  const auto w = check_saturation_in_linear_spec(12.0 / 400.0, true, "settling within 0.3 s");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].code, GuardRailCode::kSaturationInLinearSpec);
  EXPECT_DOUBLE_EQ(w[0].value, 0.03);
  EXPECT_EQ(w[0].threshold, 0.0);
  EXPECT_NE(w[0].message.find("settling within 0.3 s"), std::string::npos) << w[0].message;
  EXPECT_NE(w[0].message.find("3 %"), std::string::npos) << w[0].message;
  // No claim, no saturation, or saturation within a tolerated fraction: no warning.
  EXPECT_TRUE(check_saturation_in_linear_spec(0.03, false, "x").empty());
  EXPECT_TRUE(check_saturation_in_linear_spec(0.0, true, "x").empty());
  GuardRailOptions o;
  o.max_saturated_fraction = 0.05;
  EXPECT_TRUE(check_saturation_in_linear_spec(0.03, true, "x", o).empty());
  EXPECT_THROW(check_saturation_in_linear_spec(1.5, true, "x"), InputError);
  EXPECT_THROW(check_saturation_in_linear_spec(std::nan(""), true, "x"), InputError);
}

TEST(GuardRails, DiscreteRiccatiResidualCheck) {
  const auto w = check_riccati_residual(1e-6);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].code, GuardRailCode::kRiccatiIllConditioned);
  EXPECT_EQ(w[0].value, 1e-6);
  EXPECT_EQ(w[0].threshold, 1e-10);
  EXPECT_EQ(check_riccati_residual(std::nan("")).size(), 1u);  // a NaN residual is not accurate
  EXPECT_TRUE(check_riccati_residual(1e-14).empty());
}

TEST(GuardRails, SoundDesignTriggersNone) {
  // Double integrator, Q = I, R = 1: K = [1 √3], poles −(√3 ± j)/2 (|p| = 1 rad/s), controller
  // and Tustin map at 100 Hz.
  Matrix A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const Matrix Q = Matrix::Identity(2, 2), R = Matrix::Identity(1, 1);
  const auto r = lqr(A, B, Q, R);
  EXPECT_TRUE(check_controllability(A, B).empty());
  EXPECT_TRUE(check_riccati(A, B, Q, R, Matrix(0, 0), r.S).empty());
  EXPECT_TRUE(check_tustin_sample_time(r.poles, 0.01).empty());
  EXPECT_TRUE(check_controller_sample_time(r.poles, 0.01).empty());
  EXPECT_LT(riccati_condition_estimate(A, B, Q, R, Matrix(0, 0), r.S), 10.0);
}

TEST(GuardRails, BadArgumentsAreInputErrors) {
  ComplexVector p(1);
  p << Complex(-1.0, 0.0);
  EXPECT_THROW(check_tustin_sample_time(p, 0.0), InputError);
  EXPECT_THROW(check_controller_sample_time(p, std::nan("")), InputError);
  p(0) = Complex(std::numeric_limits<double>::infinity(), 0.0);
  EXPECT_THROW(check_controller_sample_time(p, 0.01), InputError);
  EXPECT_THROW(check_controllability(Matrix::Zero(2, 3), Matrix::Zero(2, 1)), InputError);
  EXPECT_THROW(check_riccati(Matrix::Zero(2, 2), Matrix::Ones(2, 1), Matrix::Identity(2, 2),
                             -Matrix::Identity(1, 1), Matrix(0, 0), Matrix::Identity(2, 2)),
               InputError);
}

}  // namespace
}  // namespace quadlab::design
