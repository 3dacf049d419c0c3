#include "quadlab/models/linearize.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadlab/lti/analysis.h"
#include "quadlab/sim/integrators.h"

namespace quadlab::models {
namespace {

// Central finite differences of f, step h_j = 1e-6·max(1, |v_j|): truncation O(h²·f''') ≈ 1e-10
// and rounding O(eps·|f|/h) ≈ 1e-9 for |f| ~ 10, so agreement to 1e-7 is the right test.
void finite_difference(const QuadrotorParams& P, const TrimPoint& t, Matrix& A, Matrix& B) {
  A.resize(12, 12);
  B.resize(12, 4);
  for (int j = 0; j < 16; ++j) {
    State6 xp = t.x, xm = t.x;
    Input6 up = t.u, um = t.u;
    double& vp = j < 12 ? xp[j] : up[j - 12];
    double& vm = j < 12 ? xm[j] : um[j - 12];
    const double h = 1e-6 * std::max(1.0, std::abs(vp));
    vp += h;
    vm -= h;
    const State6 d = (quadrotor_derivative<double>(P, xp, up) - quadrotor_derivative<double>(P, xm, um)) / (2 * h);
    if (j < 12) A.col(j) = d; else B.col(j - 12) = d;
  }
}

TEST(Linearize, HoverIsEquilibriumAndMatchesEquation3_16) {
  const QuadrotorParams P;
  const Linearization lin = linearize_hover(P);
  EXPECT_LT(lin.equilibrium_residual, 1e-15);
  EXPECT_EQ(lin.controllability_rank, 12);
  const double g = P.gravity_m_s2, h = P.rotor_inertia_kg_m2 * P.gyro_rotor_speed_rad_s;
  Matrix A = Matrix::Zero(12, 12), B = Matrix::Zero(12, 4);
  A(kX, kVx) = A(kY, kVy) = A(kZ, kVz) = 1;
  A(kVx, kTheta) = -g;
  A(kVy, kPhi) = g;
  A(kPhi, kP) = A(kTheta, kQ) = A(kPsi, kR) = 1;
  A(kP, kQ) = -h / P.Ixx_kg_m2;
  A(kQ, kP) = h / P.Iyy_kg_m2;
  B(kVz, kU1) = -1 / P.mass_kg;
  B(kP, kU2) = 1 / P.Ixx_kg_m2;
  B(kQ, kU3) = 1 / P.Iyy_kg_m2;
  B(kR, kU4) = 1 / P.Izz_kg_m2;
  // Automatic differentiation is exact up to rounding of each product: 1e-14 absolute.
  EXPECT_LT((lin.A - A).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((lin.B - B).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Linearize, JacobiansAgreeWithFiniteDifferencesAwayFromHover) {
  for (auto kin : {Kinematics::kSmallAngle, Kinematics::kFullEuler}) {
    QuadrotorParams P;
    P.kinematics = kin;
    TrimPoint t;
    t.x << 0.5, -1, -2, 0.3, -0.4, 0.1, 0.3, -0.2, 1.1, 0.7, -0.5, 0.9;
    t.u << 11.0, 0.02, -0.01, 0.004;
    const Linearization lin = linearize(P, t);
    EXPECT_GT(lin.equilibrium_residual, 0.1);  // not a trim: f ≠ 0, Jacobians still exact
    Matrix Afd, Bfd;
    finite_difference(P, t, Afd, Bfd);
    EXPECT_LT((lin.A - Afd).cwiseAbs().maxCoeff(), 1e-7) << to_string(kin);
    EXPECT_LT((lin.B - Bfd).cwiseAbs().maxCoeff(), 1e-7) << to_string(kin);
    EXPECT_GT(lin.A.cwiseAbs().maxCoeff(), 1.0);
  }
}

TEST(Linearize, NonlinearAtSmallAmplitudeEqualsLinear) {
  // Same initial perturbation δ·ε and input perturbation, both models integrated by the same RK4
  // for 1 s; the difference is second order in ε.
  const QuadrotorParams P;
  const Linearization lin = linearize_hover(P);
  State6 dir;
  dir << 0.1, -0.2, 0.3, 0.05, 0.1, -0.1, 1.0, -0.8, 0.6, 0.5, -0.4, 0.3;
  Input6 du(0.5, 0.002, -0.003, 0.001);
  const auto rel_error = [&](double eps) {
    State6 xn = lin.trim.x + eps * dir;
    State6 xl = eps * dir;  // perturbation state of the linear model
    const Input6 un = lin.trim.u + eps * du;
    const Input6 ul = eps * du;
    const double h = 1e-3;
    for (int k = 0; k < 1000; ++k) {
      sim::rk4_step([&](double, const State6& s) { return quadrotor_derivative<double>(P, s, un); }, k * h, h, xn);
      sim::rk4_step([&](double, const State6& s) { return State6(lin.A * s + lin.B * ul); }, k * h, h, xl);
    }
    return (xn - lin.trim.x - xl).norm() / xl.norm();
  };
  const double e1 = rel_error(1e-4), e2 = rel_error(1e-3);
  EXPECT_LT(e1, 1e-3);
  // Quadratic remainder: the relative error grows ~linearly with ε (factor 10 for 10× ε).
  EXPECT_GT(e2 / e1, 5.0);
  EXPECT_LT(e2 / e1, 20.0);
}

TEST(Linearize, SubsystemsAndTransferFunctions) {
  const QuadrotorParams P;
  const HoverSubsystems s = hover_subsystems(P);
  EXPECT_EQ(s.neglected_coupling, 0.0);
  EXPECT_EQ(s.altitude.nx(), 2);
  EXPECT_DOUBLE_EQ(s.altitude.B()(1, 0), -1 / P.mass_kg);
  EXPECT_EQ(s.attitude.nx(), 8);
  EXPECT_EQ(s.attitude.nu(), 3);
  EXPECT_DOUBLE_EQ(s.attitude.A()(0, 3), -P.gravity_m_s2);  // v̇x = −g θ (script's A_at row 1)
  EXPECT_DOUBLE_EQ(s.attitude.A()(1, 2), P.gravity_m_s2);
  EXPECT_DOUBLE_EQ(s.attitude.A()(5, 6), -P.rotor_inertia_kg_m2 * P.gyro_rotor_speed_rad_s / P.Ixx_kg_m2);
  EXPECT_DOUBLE_EQ(s.xy.B()(2, 1), -P.gravity_m_s2);  // eq. 3.55: v̇x = −g θ
  EXPECT_DOUBLE_EQ(s.xy.B()(3, 0), P.gravity_m_s2);
  EXPECT_EQ(s.attitude_states[2], "phi");

  const auto tfs = open_loop_transfer_functions(P);
  ASSERT_EQ(tfs.size(), 6u);
  EXPECT_DOUBLE_EQ(tfs[0].gain, -P.gravity_m_s2);
  EXPECT_DOUBLE_EQ(tfs[2].gain, -1 / P.mass_kg);
  EXPECT_DOUBLE_EQ(tfs[5].gain, 1 / P.Izz_kg_m2);
  // Independent check with Jr = 0: C (sI − A)⁻¹ B at s = 2j equals gain/s² = −gain/4.
  QuadrotorParams P0 = P;
  P0.rotor_inertia_kg_m2 = 0;
  const Linearization lin = linearize_hover(P0);
  const Eigen::MatrixXcd sIA = Complex(0, 2) * Eigen::MatrixXcd::Identity(12, 12) - lin.A.cast<Complex>();
  const Eigen::MatrixXcd G = sIA.partialPivLu().solve(lin.B.cast<Complex>());
  const auto tf0 = open_loop_transfer_functions(P0);
  EXPECT_NEAR(G(kPhi, kU2).real(), -tf0[3].gain / 4, 1e-12);
  EXPECT_NEAR(G(kZ, kU1).real(), -tf0[2].gain / 4, 1e-12);
}

}  // namespace
}  // namespace quadlab::models
