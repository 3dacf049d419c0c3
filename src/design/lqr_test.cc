#include "quadlab/design/lqr.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadlab/core/error.h"
#include "quadlab/design/bryson.h"
#include "quadlab/lti/analysis.h"
#include "test_helpers.h"
#include "testdata_6dof.h"

namespace quadlab::design {
namespace {

using testing::expect_printed;
using testing::random_matrix;
using testing::random_pd;
using testing::rel_diff;

TEST(Lqr, DoubleIntegratorAnalytic) {
  // ẍ = u, Q = I, R = 1: S = [√3 1; 1 √3], K = [1 √3] (closed form of the 2×2 CARE).
  Matrix A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const auto r = lqr(A, B, Matrix::Identity(2, 2), Matrix::Identity(1, 1));
  // 1e-12: the Schur solution plus a Newton step is accurate to a few ulps on this problem.
  EXPECT_NEAR(r.K(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(r.K(0, 1), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(r.S(0, 0), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(r.S(0, 1), 1.0, 1e-12);
  EXPECT_NEAR(r.S(1, 1), std::sqrt(3.0), 1e-12);
  EXPECT_LT(r.residual, 1e-14);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_TRUE(r.uncontrollable_modes.empty());
}

TEST(Lqr, ThesisAltitudeGainAndPoles) {
  const auto l = testdata::altitude();
  const auto r = lqr(l.A, l.B, l.Q, l.R);
  expect_printed(r.K(0, 0), "-45.437555", "K z");
  expect_printed(r.K(0, 1), "-10.322856", "K vz");
  expect_printed(r.K(0, 2), "100.000000", "K dz");
  expect_printed(r.poles(0).real(), "-5.106590", "real pole");
  expect_printed(r.poles(1).real(), "-2.457800", "pair real");
  expect_printed(r.poles(2).imag(), "3.601582", "pair imag");
}

TEST(Lqr, ThesisXyGainsAndPoles) {
  const auto l = testdata::xy();
  const auto r = lqr(l.A, l.B, l.Q, l.R);
  const double gain_tol = 1e-9 * r.K.norm();  // structural zeros come out at rounding level
  const double phi[] = {0, 340.288223, 0, 57.898032, 0, -1000};
  const double theta[] = {-340.288223, 0, -57.898032, 0, 1000, 0};
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(r.K(0, j), phi[j], std::max(gain_tol, phi[j] == 0 ? 0.0 : 1e-6)) << j;
    EXPECT_NEAR(r.K(1, j), theta[j], std::max(gain_tol, theta[j] == 0 ? 0.0 : 1e-6)) << j;
  }
  expect_printed(r.poles(0).real(), "-562.07160", "fast pole");
  expect_printed(r.poles(1).real(), "-562.07160", "fast pole (double)");
  expect_printed(r.poles(2).real(), "-2.954049", "pair real");
  expect_printed(std::abs(r.poles(2).imag()), "2.954130", "pair imag");
}

// SPEC.md's attitude gains are MATLAB's, printed by the thesis. MATLAB solved the singular problem
// as if it were regular (its two spurious poles at ≈ −5e-8 show an effective shift), which
// perturbs the entries on the uncontrollable directions: the vx and vy columns agree with the
// exact gain to 1e-3 relative only (the exact values, checked against Octave's lqr(A − εI)
// extrapolated to ε → 0 in golden_test.cc, are −5.95356e-4 and −0.00297678). All other entries
// agree to the printed digits (or 5e-8 relative where the thesis printed more digits than
// MATLAB's solve had).
void expect_attitude_gains(const LqrResult& r) {
  const char* L[] = {"-5.9534e-4", "0.0442913", "19.144326", "0.244411", "0", "1.024486",
                     "-0.0016292", "0", "-114.36417", "-1.537263", "0"};
  const char* M[] = {"-0.221457", "-0.0029750", "-1.222015", "86.104131", "0", "-0.041848",
                     "3.599145", "0", "7.68632", "-571.82081", "0"};
  for (int j = 0; j < 11; ++j) {
    for (int row = 0; row < 2; ++row) {
      const std::string printed = row == 0 ? L[j] : M[j];
      const double v = std::stod(printed);
      if (j <= 1) {
        EXPECT_NEAR(r.K(row, j), v, 1e-3 * std::abs(v)) << row << "," << j;
      } else if (std::abs(r.K(row, j) - v) > 5e-8 * std::abs(v)) {
        expect_printed(r.K(row, j), printed, "row " + std::to_string(row) + " col " + std::to_string(j));
      }
    }
  }
  for (int j : {0, 1, 2, 3, 5, 6, 8, 9}) EXPECT_NEAR(r.K(2, j), 0.0, 1e-9) << j;
  expect_printed(r.K(2, 4), "1.150811", "N psi");
  expect_printed(r.K(2, 7), "0.408104", "N r");
  expect_printed(r.K(2, 10), "-1.591549", "N dpsi");
}

TEST(Lqr, ThesisAttitudeIsNotStabilizableButHasTheUniqueGainOfEq344) {
  const auto l = testdata::attitude();
  const auto r = lqr(l.A, l.B, l.Q, l.R);
  EXPECT_EQ(r.n_controllable, 9);
  expect_attitude_gains(r);
  // Poles: the 9 controllable ones as SPEC.md, and the two uncontrollable ones exactly at 0
  // (MATLAB printed ≈ −5e-8 for them).
  const char* re[] = {"-193.4833", "-31.9790", "-14.4522", "-14.4522", "-13.1170",
                      "-13.1170", "-11.2295", "-1.58539", "-1.58539"};
  for (int i = 0; i < 9; ++i) expect_printed(r.poles(i).real(), re[i], "pole " + std::to_string(i));
  expect_printed(std::abs(r.poles(2).imag()), "2.1101", "pair 1 imag");
  expect_printed(std::abs(r.poles(4).imag()), "3.0124", "pair 2 imag");
  expect_printed(std::abs(r.poles(7).imag()), "1.57720", "pair 3 imag");
  EXPECT_LT(std::abs(r.poles(9)), 1e-10);
  EXPECT_LT(std::abs(r.poles(10)), 1e-10);
  // The named modes: vx − g·dθ and vy + g·dφ (states vx vy φ θ ψ p q r dφ dθ dψ).
  ASSERT_EQ(r.uncontrollable_modes.size(), 2u);
  Vector w1 = Vector::Zero(11), w2 = Vector::Zero(11);
  w1(0) = 1.0;
  w1(9) = -testdata::kG;
  w2(1) = 1.0;
  w2(8) = testdata::kG;
  EXPECT_LT((r.uncontrollable_modes[0].direction.real() - w1).norm(), 1e-9);
  EXPECT_LT((r.uncontrollable_modes[1].direction.real() - w2).norm(), 1e-9);
  EXPECT_LT(std::abs(r.uncontrollable_modes[0].eigenvalue), 1e-12);
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings[0].find("not controllable (rank 9 of 11)"), std::string::npos);
  EXPECT_TRUE(r.cost_on_controllable_subspace_only);
  EXPECT_LT(r.residual, 1e-10);
}

TEST(Lqr, AttitudeGainIsTheLimitOfShiftedDesigns) {
  // lqr(A − εI) is stabilizable for ε > 0; its gain converges to ours linearly in ε.
  const auto l = testdata::attitude();
  const auto exact = lqr(l.A, l.B, l.Q, l.R);
  const Matrix I = Matrix::Identity(11, 11);
  const auto k1 = lqr(l.A - 1e-4 * I, l.B, l.Q, l.R);
  const auto k2 = lqr(l.A - 1e-5 * I, l.B, l.Q, l.R);
  const double e1 = rel_diff(k1.K, exact.K), e2 = rel_diff(k2.K, exact.K);
  EXPECT_LT(e2, e1 / 5.0);  // first-order convergence (ratio ≈ 10)
  EXPECT_LT(e2, 1e-4);
  EXPECT_EQ(k1.n_controllable, 9);            // shifting A keeps the modes uncontrollable …
  EXPECT_FALSE(k1.cost_on_controllable_subspace_only);  // … but makes them stable
}

TEST(Lqr, Table41IyyGivesTheDifferentThetaGain) {
  const auto l = testdata::attitude(testdata::kIyyTable);
  const auto r = lqr(l.A, l.B, l.Q, l.R);
  expect_printed(r.K(1, 3), "86.17813", "M row θ gain with Iyy = 16.83e-3");
}

TEST(Lqr, BrysonReproducesTheScriptAttitudeWeights) {
  using std::numbers::pi;
  const double d10 = pi * 10 / 180;
  Vector xmax(11), umax(3);
  xmax << 10 / 3.6, 10 / 3.6, d10, d10, 2 * pi, pi, pi, pi, d10 * 0.1, d10 * 0.1, 0.2 * pi;
  umax << 2, 10, 1;
  const auto w = bryson(xmax, umax);
  const auto l = testdata::attitude();
  EXPECT_LT(rel_diff(w.Q, l.Q), 1e-15);
  EXPECT_LT(rel_diff(w.R, l.R), 1e-15);
  expect_printed(w.Q(10, 10), "2.5330", "last weight 1/(0.1·2π)²");
}

TEST(Lqr, UnstableUncontrollableModeIsRejectedWithItsName) {
  Matrix A(2, 2), B(2, 1);
  A << 0.5, 0, 0, -1;  // x1 unstable and not reached by B
  B << 0, 1;
  try {
    lqr(A, B, Matrix::Identity(2, 2), Matrix::Identity(1, 1));
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("not stabilizable"), std::string::npos) << msg;
    EXPECT_NE(msg.find("λ = 0.5: 1·x1"), std::string::npos) << msg;
  }
}

TEST(Lqr, StableUncontrollableModeGivesFullCostMatrix) {
  // Uncontrollable mode at −2 (stable): the decomposition path must agree with the direct CARE
  // (which exists since the pair is stabilizable).
  Matrix A(3, 3), B(3, 1);
  A << 0, 1, 0.3, 0, 0, 0.2, 0, 0, -2;
  B << 0, 1, 0;
  const Matrix Q = Matrix::Identity(3, 3), R = Matrix::Identity(1, 1);
  const auto r = lqr(A, B, Q, R);
  EXPECT_EQ(r.n_controllable, 2);
  EXPECT_FALSE(r.cost_on_controllable_subspace_only);
  const auto direct = solve_care(A, B, Q, R, Matrix(0, 0));
  // 1e-10: two different exact methods on a well-conditioned 3-state problem.
  EXPECT_LT(rel_diff(r.K, direct.K), 1e-10);
  EXPECT_LT(rel_diff(r.S, direct.X), 1e-10);
}

TEST(Lqr, RejectsBadWeights) {
  Matrix A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const Matrix I = Matrix::Identity(2, 2);
  EXPECT_THROW(lqr(A, B, I, Matrix::Constant(1, 1, 0.0)), InputError);   // R not PD
  EXPECT_THROW(lqr(A, B, I, Matrix::Constant(1, 1, -1.0)), InputError);  // R not PD
  Matrix Qn = I;
  Qn(0, 0) = -1;
  EXPECT_THROW(lqr(A, B, Qn, Matrix::Identity(1, 1)), InputError);  // Q not PSD
  Matrix Qa = I;
  Qa(0, 1) = 0.5;
  EXPECT_THROW(lqr(A, B, Qa, Matrix::Identity(1, 1)), InputError);  // Q not symmetric
  EXPECT_THROW(lqr(A, B, Matrix::Identity(3, 3), Matrix::Identity(1, 1)), InputError);
}

TEST(Lqr, UndetectableModeOnTheAxisIsNumericalError) {
  // Double integrator with Q weighting only the velocity: the position mode at s = 0 is
  // unobservable in the cost, the Hamiltonian has eigenvalues at 0: no stabilizing solution.
  Matrix A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  Matrix Q = Matrix::Zero(2, 2);
  Q(1, 1) = 1;
  EXPECT_THROW(lqr(A, B, Q, Matrix::Identity(1, 1)), NumericalError);
}

TEST(Lqr, PropertiesOnRandomSystems) {
  std::mt19937 g(7);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Index n = 2 + trial, m = 1 + trial % 3;
    const Matrix A = random_matrix(g, n, n), B = random_matrix(g, n, m);
    const Matrix Q = random_pd(g, n, 0.1), R = random_pd(g, m, 0.5);
    const Matrix N = 0.1 * random_matrix(g, n, m);
    const auto r = lqr(A, B, Q, R, N);
    EXPECT_EQ(r.n_controllable, n) << trial;
    EXPECT_LT(r.residual, 1e-12) << trial;
    EXPECT_LT(care_residual(A, B, Q, R, N, r.S), 1e-12) << trial;
    for (Eigen::Index i = 0; i < n; ++i) EXPECT_LT(r.poles(i).real(), 0.0);
    EXPECT_LT(rel_diff(r.S, r.S.transpose()), 1e-14);
    const auto d = dlqr(A / (1.2 * std::sqrt(double(n))), B, Q, R, N);
    EXPECT_LT(d.residual, 1e-12) << trial;
    for (Eigen::Index i = 0; i < n; ++i) EXPECT_LT(std::abs(d.poles(i)), 1.0);
  }
}

TEST(Lqr, SimulatedCostEqualsQuadraticForm) {
  // J = ∫ (xᵀQx + uᵀRu + 2xᵀNu) dt along ẋ = (A − BK)x, integrated by RK4 together with the
  // state, equals x0ᵀSx0. Step 1e-3 s over 40 s: RK4 error ≈ (h·|λmax|)⁴ ≈ 1e-9 relative.
  std::mt19937 g(11);
  const Eigen::Index n = 4, m = 2;
  const Matrix A = 0.5 * random_matrix(g, n, n), B = random_matrix(g, n, m);
  const Matrix Q = random_pd(g, n, 0.5), R = random_pd(g, m, 0.5);
  const Matrix N = 0.1 * random_matrix(g, n, m);
  const auto r = lqr(A, B, Q, R, N);
  const Matrix Acl = A - B * r.K;
  ASSERT_LT(r.poles(n - 1).real(), -0.3);
  const Matrix W = Q - N * r.K - r.K.transpose() * N.transpose() + r.K.transpose() * R * r.K;
  Vector z0 = Vector::Zero(n + 1);
  z0.head(n) << 1.0, -0.5, 0.25, 2.0;
  const auto f = [&](const Vector& z) {
    Vector dz(n + 1);
    dz.head(n) = Acl * z.head(n);
    dz(n) = z.head(n).dot(W * z.head(n));
    return dz;
  };
  const Vector zT = testing::rk4(f, z0, 1e-3, 40000);
  const double expected = z0.head(n).dot(r.S * z0.head(n));
  EXPECT_NEAR(zT(n), expected, 1e-8 * expected);
  EXPECT_LT(zT.head(n).norm(), 1e-4);  // the tail left out of the integral is negligible
}

TEST(Dlqr, ScalarAnalytic) {
  // x[k+1] = x + u, Q = R = 1: X = 1 + X − X²/(1 + X) → X² − X − 1 = 0, X = φ (golden ratio),
  // K = X/(1 + X) = 1/φ.
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const auto r = dlqr(Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1));
  EXPECT_NEAR(r.S(0, 0), phi, 1e-14);
  EXPECT_NEAR(r.K(0, 0), 1.0 / phi, 1e-14);
}

TEST(Dlqr, UncontrollableModeAtZEqualsOne) {
  // Discrete version of the attitude structure: an accumulator mode that B cannot reach.
  const auto l = testdata::attitude();
  const double Ts = 0.01;
  const Matrix Ad = (Matrix::Identity(11, 11) + Ts * l.A);  // Euler: keeps the structure exactly
  const Matrix Bd = Ts * l.B;
  const auto r = dlqr(Ad, Bd, Ts * l.Q, Ts * l.R);
  EXPECT_EQ(r.n_controllable, 9);
  ASSERT_EQ(r.uncontrollable_modes.size(), 2u);
  EXPECT_NEAR(r.uncontrollable_modes[0].eigenvalue.real(), 1.0, 1e-12);
  // The limit of the stabilizable designs for (1 − ε)·Ad as ε → 0 (first order in ε).
  const auto shifted = dlqr((1.0 - 1e-6) * Ad, Bd, Ts * l.Q, Ts * l.R);
  EXPECT_LT(rel_diff(shifted.K, r.K), 1e-3);
  EXPECT_LT(r.residual, 1e-9);
  int on_circle = 0;
  for (Eigen::Index i = 0; i < 11; ++i) {
    if (std::abs(std::abs(r.poles(i)) - 1.0) < 1e-9) ++on_circle;
    else EXPECT_LT(std::abs(r.poles(i)), 1.0);
  }
  EXPECT_EQ(on_circle, 2);
}

}  // namespace
}  // namespace quadlab::design
