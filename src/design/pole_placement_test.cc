#include "quadlab/design/pole_placement.h"

#include <gtest/gtest.h>

#include <random>

#include "quadlab/core/error.h"
#include "quadlab/design/specs.h"
#include "quadlab/lti/analysis.h"
#include "test_helpers.h"

namespace quadlab::design {
namespace {

using testing::expect_printed;

Matrix rig_B() {
  Matrix B(2, 2);
  B << 0, 0, 61.78827, -71.70997;  // thesis 000 eq. 3.8 [deg/s² per µs]
  return B;
}
Matrix double_integrator() {
  Matrix A(2, 2);
  A << 0, 1, 0, 0;
  return A;
}

TEST(Place, RigRedundantInputsReproduceThesisGain) {
  const auto specs = poles_from_specs(0.3, 1.0);
  const auto r = place(double_integrator(), rig_B(), specs.poles);
  expect_printed(r.K(0, 0), "1.796473", "K11");
  expect_printed(r.K(0, 1), "0.183891", "K12");
  expect_printed(r.K(1, 0), "-2.084943", "K21");
  expect_printed(r.K(1, 1), "-0.213420", "K22");
  EXPECT_EQ(r.rank_B, 1);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("minimum-norm"), std::string::npos);
  // Closed loop as SPEC.md: A − BK = [0 1; −260.51213 −26.66667].
  const Matrix Acl = double_integrator() - rig_B() * r.K;
  expect_printed(Acl(1, 0), "-260.51213", "Acl21");
  expect_printed(Acl(1, 1), "-26.66667", "Acl22");
  EXPECT_LT(r.max_relative_error, 1e-13);
  // Minimum norm: K lies in the row space of B's second row (K = pinv(b)·k).
  const Vector b = rig_B().row(1).transpose();
  const Matrix proj = b * b.transpose() / b.squaredNorm();
  EXPECT_LT((proj * r.K - r.K).norm(), 1e-12 * r.K.norm());
}

TEST(Place, SingleInputAgreesWithAckermannOnSmallSystems) {
  std::mt19937 g(3);
  std::normal_distribution<double> d;
  for (int n = 2; n <= 5; ++n) {
    Matrix A(n, n), B(n, 1);
    for (int i = 0; i < n; ++i) {
      B(i, 0) = d(g);
      for (int j = 0; j < n; ++j) A(i, j) = d(g);
    }
    ComplexVector p(n);
    for (int i = 0; i < n; ++i) p(i) = -1.0 - i;
    if (n >= 3) {
      p(0) = Complex(-1, 2);
      p(1) = Complex(-1, -2);
    }
    const auto r = place(A, B, p);
    const auto a = acker(A, B, p);
    // 1e-9: Ackermann is accurate for n ≤ 5 on these draws. The achieved poles carry the
    // problem's own eigenvalue sensitivity (up to ~1e5 here), hence 1e-9 rather than eps.
    EXPECT_LT(testing::rel_diff(r.K, a.K), 1e-9) << n;
    EXPECT_LT(r.max_relative_error, 1e-9) << n;
  }
}

TEST(Place, SingleInputStaysAccurateWhereAckermannDegrades) {
  // Open-loop eigenvalues −2⁰ … −2¹¹ (in a rotated basis), b = ones, poles moved by 10 %: the
  // closed-loop eigenvectors are well conditioned but ctrb(A, b) is a badly conditioned
  // Vandermonde matrix. The orthogonal Hessenberg method keeps the poles to ~1e-13; Ackermann's
  // formula loses them entirely (and warns).
  const int n = 12;
  Matrix A = Matrix::Zero(n, n);
  ComplexVector p(n);
  for (int i = 0; i < n; ++i) {
    A(i, i) = -std::pow(2.0, i);
    p(i) = 1.1 * A(i, i);
  }
  std::mt19937 g(9);
  std::normal_distribution<double> d;
  Matrix G(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) G(i, j) = d(g);
  const Matrix Q = Eigen::HouseholderQR<Matrix>(G).householderQ();
  const Matrix Ar = Q.transpose() * A * Q, Br = Q.transpose() * Matrix::Ones(n, 1);
  const auto r = place(Ar, Br, p);
  const auto a = acker(Ar, Br, p);
  EXPECT_LT(r.max_relative_error, 1e-11);
  EXPECT_GT(a.max_relative_error, 1e-4);
  EXPECT_FALSE(a.warnings.empty());
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Place, MultiInputWithRepeatedPolesUpToRankB) {
  std::mt19937 g(5);
  std::normal_distribution<double> d;
  const int n = 6, m = 3;
  Matrix A(n, n), B(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) A(i, j) = d(g);
    for (int j = 0; j < m; ++j) B(i, j) = d(g);
  }
  ComplexVector p(n);
  p << -2.0, -2.0, -2.0, Complex(-1, 1), Complex(-1, -1), -5.0;  // −2 three times = rank(B)
  const auto r = place(A, B, p);
  // A triple eigenvalue assigned with three independent eigenvectors is non-defective, so the
  // achieved poles are accurate (no √eps splitting).
  EXPECT_LT(r.max_relative_error, 1e-9);
  EXPECT_GT(r.iterations, 0);
}

TEST(Place, FullRankSquareB) {
  Matrix A(2, 2), B(2, 2);
  A << 1, 2, 3, 4;
  B << 2, 0, 1, 1;
  ComplexVector p(2);
  p << Complex(-1, 3), Complex(-1, -3);
  const auto r = place(A, B, p);
  EXPECT_LT(r.max_relative_error, 1e-14);
}

TEST(Place, RejectsPolesNotClosedUnderConjugation) {
  ComplexVector p(2);
  p << Complex(-1, 1), Complex(-2, 0);
  try {
    place(double_integrator(), Matrix(Eigen::Vector2d(0, 1)), p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not closed under complex conjugation"), std::string::npos);
  }
}

TEST(Place, RejectsMultiplicityAboveRankB) {
  ComplexVector p(2);
  p << -3.0, -3.0;
  try {
    place(double_integrator(), rig_B(), p);  // rank(B) = 1
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("multiplicity 2 but rank(B) = 1"), std::string::npos)
        << e.what();
  }
}

TEST(Place, RejectsUncontrollablePlantNamingTheMode) {
  Matrix A(2, 2), B(2, 1);
  A << -1, 0, 0, 2;
  B << 1, 0;
  ComplexVector p(2);
  p << -1.0, -2.0;
  try {
    place(A, B, p);
    FAIL();
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("λ = 2: 1·x2"), std::string::npos) << e.what();
  }
}

TEST(Place, RejectsWrongPoleCount) {
  ComplexVector p(3);
  p << -1.0, -2.0, -3.0;
  EXPECT_THROW(place(double_integrator(), Matrix(Eigen::Vector2d(0, 1)), p), InputError);
  EXPECT_THROW(acker(double_integrator(), rig_B(), p.head(2)), InputError);  // acker: 1 input
}

}  // namespace
}  // namespace quadlab::design
