#include "quadlab/lti/analysis.h"

#include <gtest/gtest.h>

#include "quadlab/core/error.h"

namespace quadlab::lti {
namespace {

TEST(StateSpace, RejectsInconsistentShapesWithNamedMatrix) {
  try {
    StateSpace(Matrix::Zero(2, 2), Matrix::Zero(3, 1), Matrix::Zero(1, 2), Matrix::Zero(1, 1));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "B has 3 rows but A has 2");
  }
  EXPECT_THROW(StateSpace(Matrix::Zero(2, 3), Matrix::Zero(2, 1), Matrix::Zero(1, 2),
                          Matrix::Zero(1, 1)),
               InputError);
  EXPECT_THROW(StateSpace(Matrix::Zero(2, 2), Matrix::Zero(2, 1), Matrix::Zero(1, 3),
                          Matrix::Zero(1, 1)),
               InputError);
  EXPECT_THROW(StateSpace(Matrix::Zero(2, 2), Matrix::Zero(2, 1), Matrix::Zero(1, 2),
                          Matrix::Zero(2, 1)),
               InputError);
}

TEST(StateSpace, RejectsNonFiniteEntriesAndBadSampleTime) {
  Matrix A = Matrix::Zero(2, 2);
  A(1, 0) = std::nan("");
  EXPECT_THROW(StateSpace::full_state(A, Matrix::Ones(2, 1)), InputError);
  EXPECT_THROW(StateSpace::full_state(Matrix::Zero(2, 2), Matrix::Ones(2, 1), -0.1), InputError);
  EXPECT_THROW(StateSpace::full_state(Matrix::Zero(2, 2), Matrix::Ones(2, 1),
                                      std::numeric_limits<double>::infinity()),
               InputError);
}

TEST(Analysis, PolesOfRigClosedLoopMatchThesis) {
  Matrix A(2, 2);
  A << 0, 1, -260.51213, -26.66667;
  const auto p = sorted_eigenvalues(A);
  ASSERT_EQ(p.size(), 2);
  EXPECT_NEAR(p(0).real(), -13.333335, 1e-6);
  EXPECT_NEAR(p(0).imag(), -9.095842, 1e-5);
  EXPECT_NEAR(p(1).imag(), 9.095842, 1e-5);
}

TEST(Analysis, ControllabilityRankOfDoubleIntegratorAndRankDeficientPair) {
  Matrix A(2, 2);
  A << 0, 1, 0, 0;
  Matrix B(2, 1);
  B << 0, 1;
  EXPECT_EQ(numerical_rank(ctrb(A, B)).rank, 2);
  Matrix B2(2, 1);
  B2 << 1, 0;  // force on position only: velocity unreachable
  EXPECT_EQ(numerical_rank(ctrb(A, B2)).rank, 1);
  Matrix C(1, 2);
  C << 0, 1;  // velocity measured: position unobservable
  EXPECT_EQ(numerical_rank(obsv(A, C)).rank, 1);
}

TEST(Analysis, DcGainFiniteAndInfinite) {
  // First-order lag 2/(s+4): G(0) = 0.5.
  StateSpace lag(Matrix::Constant(1, 1, -4.0), Matrix::Constant(1, 1, 2.0),
                 Matrix::Constant(1, 1, 1.0), Matrix::Zero(1, 1));
  EXPECT_NEAR(dc_gain(lag)(0, 0), 0.5, 1e-15);
  // Integrator: infinite.
  StateSpace integ(Matrix::Zero(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1));
  EXPECT_TRUE(std::isinf(dc_gain(integ)(0, 0)));
  // Discrete lag 0.5/(z-0.5): G(1) = 1.
  StateSpace dlag(Matrix::Constant(1, 1, 0.5), Matrix::Constant(1, 1, 0.5),
                  Matrix::Ones(1, 1), Matrix::Zero(1, 1), 0.1);
  EXPECT_NEAR(dc_gain(dlag)(0, 0), 1.0, 1e-15);
}

TEST(Analysis, StateFeedbackClosedLoopAndShapeCheck) {
  Matrix A(2, 2);
  A << 0, 1, 0, 0;
  Matrix B(2, 1);
  B << 0, 1;
  const auto sys = StateSpace::full_state(A, B);
  Matrix K(1, 2);
  K << 1.0, std::sqrt(3.0);
  const auto cl = state_feedback(sys, K);
  EXPECT_DOUBLE_EQ(cl.A()(1, 0), -1.0);
  EXPECT_DOUBLE_EQ(cl.A()(1, 1), -std::sqrt(3.0));
  EXPECT_THROW(state_feedback(sys, Matrix::Zero(2, 2)), InputError);
}

}  // namespace
}  // namespace quadlab::lti
