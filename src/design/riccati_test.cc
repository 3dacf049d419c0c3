// Tests of the CARE algorithms: the sign-function method (default) against Laub's Schur method
// (the previous default, kept as an option and as the fallback), its fallback on problems it
// cannot handle, and the refinement threshold. The cross-tool goldens (Octave) are in
// golden_test.cc and run with the default method.
#include "quadlab/design/riccati.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "quadlab/core/error.h"
#include "quadlab/design/guard_rails.h"
#include "test_helpers.h"

namespace quadlab::design {
namespace {

using testing::random_matrix;
using testing::random_pd;
using testing::rel_diff;

RiccatiOptions schur_options() {
  RiccatiOptions o;
  o.care_method = CareMethod::kSchur;
  o.refinement_threshold = 0.0;  // the previous behaviour: refine to rounding level
  return o;
}

TEST(Care, SignMethodAgreesWithSchurMethodOnRandomSystems) {
  std::mt19937 g(2024);
  int sign_used = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const Eigen::Index n = 1 + trial % 16, m = 1 + trial % 4;
    const Matrix A = random_matrix(g, n, n), B = random_matrix(g, n, m);
    const Matrix Q = random_pd(g, n, 0.1), R = random_pd(g, m, 0.5);
    const Matrix N = trial % 2 ? Matrix(0.1 * random_matrix(g, n, m)) : Matrix(0, 0);
    const auto s = solve_care(A, B, Q, R, N);
    const auto l = solve_care(A, B, Q, R, N, schur_options());
    EXPECT_EQ(l.method, CareMethod::kSchur);
    if (s.method == CareMethod::kSignFunction) {
      ++sign_used;
      EXPECT_GT(s.sign_iterations, 0) << trial;
    }
    // Forward-error bound: both solutions are within κ·residual of the exact one (first-order
    // perturbation theory, κ the condition estimate of design/guard_rails.h), so they agree to
    // κ·(r₁ + r₂); a factor 10 covers the estimate's looseness. Some of these random problems
    // are ill-conditioned (κ·ε ≈ 1e-8 for one of them), which a fixed tolerance would ignore.
    const double kappa = riccati_condition_estimate(A, B, Q, R, N, l.X);
    const double bound = 10.0 * kappa * (s.residual + l.residual) + 1e-13;
    EXPECT_LT(rel_diff(s.X, l.X), bound) << "trial " << trial << ", n " << n << ", κ " << kappa;
    EXPECT_LT(rel_diff(s.K, l.K), bound) << "trial " << trial;
    // The default method is never less accurate than the Schur method (it falls back to the
    // Schur solution when refinement cannot bring its own below the threshold).
    EXPECT_LE(s.residual, std::max(1e-12, l.residual)) << trial;
    EXPECT_NEAR(care_residual(A, B, Q, R, N, s.X), s.residual, 1e-3 * s.residual) << trial;
    EXPECT_LT(rel_diff(s.X, s.X.transpose()), 1e-15) << trial;
  }
  // The fallback is for hard problems only: almost all of these take the sign path.
  EXPECT_GE(sign_used, 20);
}

TEST(Care, DoubleIntegratorAnalyticWithBothMethods) {
  // ẍ = u, Q = I, R = 1: X = [√3 1; 1 √3].
  Matrix A(2, 2), B(2, 1), X(2, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const double r3 = std::sqrt(3.0);
  X << r3, 1, 1, r3;
  for (const CareMethod m : {CareMethod::kSignFunction, CareMethod::kSchur}) {
    RiccatiOptions o;
    o.care_method = m;
    const auto s = solve_care(A, B, Matrix::Identity(2, 2), Matrix::Identity(1, 1), Matrix(0, 0), o);
    EXPECT_EQ(s.method, m);
    EXPECT_LT(rel_diff(s.X, X), 1e-14);
  }
}

TEST(Care, EigenvalueOnTheImaginaryAxisFallsBackAndIsDiagnosed) {
  // Undetectable mode at s = 0 (Q weights only the velocity): the Hamiltonian is singular, the
  // sign iteration cannot start, and the Schur method's diagnosis is what the user sees.
  Matrix A(2, 2), B(2, 1), Q = Matrix::Zero(2, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  Q(1, 1) = 1;
  for (const CareMethod m : {CareMethod::kSignFunction, CareMethod::kSchur}) {
    RiccatiOptions o;
    o.care_method = m;
    try {
      solve_care(A, B, Q, Matrix::Identity(1, 1), Matrix(0, 0), o);
      FAIL() << "expected NumericalError";
    } catch (const NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("eigenvalue on the imaginary axis"), std::string::npos)
          << e.what();
    }
  }
}

TEST(Care, OscillatoryUnobservableModeOnTheAxisIsDiagnosed) {
  // Undamped oscillator x1'' = −x1 not weighted by Q and not reached by B: Hamiltonian
  // eigenvalues ±j; the sign iteration's iterates are singular or it does not converge.
  Matrix A = Matrix::Zero(3, 3), B = Matrix::Zero(3, 1), Q = Matrix::Zero(3, 3);
  A(0, 1) = 1;
  A(1, 0) = -1;
  A(2, 2) = -1;
  B(2, 0) = 1;
  Q(2, 2) = 1;
  EXPECT_THROW(solve_care(A, B, Q, Matrix::Identity(1, 1), Matrix(0, 0)), NumericalError);
}

TEST(Care, LightlyDampedIllConditionedProblemAgreesWithSchur) {
  // A chain of lightly damped modes (ζ = 1e-4) with a tiny state weight: Hamiltonian eigenvalues
  // within ~1e-4 of the imaginary axis and X with a large spread. Both methods must agree to the
  // problem's accuracy: 1e-8 relative (the goldens' tolerance).
  const Eigen::Index modes = 6, n = 2 * modes;
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, 2);
  for (Eigen::Index k = 0; k < modes; ++k) {
    const double w = 1.0 + 0.7 * k;
    A(2 * k, 2 * k + 1) = 1.0;
    A(2 * k + 1, 2 * k) = -w * w;
    A(2 * k + 1, 2 * k + 1) = -2e-4 * w;
    B(2 * k + 1, k % 2) = 1.0 / (1.0 + k);
  }
  const Matrix Q = 1e-6 * Matrix::Identity(n, n), R = Matrix::Identity(2, 2);
  const auto s = solve_care(A, B, Q, R, Matrix(0, 0));
  const auto l = solve_care(A, B, Q, R, Matrix(0, 0), schur_options());
  EXPECT_LT(rel_diff(s.X, l.X), 1e-8);
  EXPECT_LT(rel_diff(s.K, l.K), 1e-8);
  EXPECT_LT(s.residual, 1e-12);
}

TEST(Care, RefinementThresholdControlsTheNewtonSteps) {
  std::mt19937 g(5);
  const Eigen::Index n = 10, m = 3;
  const Matrix A = random_matrix(g, n, n), B = random_matrix(g, n, m);
  const Matrix Q = random_pd(g, n, 0.1), R = random_pd(g, m, 0.5);
  RiccatiOptions none;
  none.max_refinement_steps = 0;
  const auto raw = solve_care(A, B, Q, R, Matrix(0, 0), none);
  EXPECT_EQ(raw.iterations, 0);
  RiccatiOptions loose;
  loose.refinement_threshold = 2.0 * raw.residual;  // already good enough: no step
  EXPECT_EQ(solve_care(A, B, Q, R, Matrix(0, 0), loose).iterations, 0);
  RiccatiOptions tight;
  tight.refinement_threshold = 0.0;  // refine to rounding level (4ε)
  const auto fine = solve_care(A, B, Q, R, Matrix(0, 0), tight);
  EXPECT_LE(fine.residual, raw.residual);
  if (raw.residual > 4 * std::numeric_limits<double>::epsilon()) {
    EXPECT_GE(fine.iterations, 1);
  }
}

}  // namespace
}  // namespace quadlab::design
