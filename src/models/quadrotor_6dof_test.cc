#include "quadlab/models/quadrotor_6dof.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadlab/core/error.h"
#include "quadlab/sim/integrators.h"

namespace quadlab::models {
namespace {

State6 sample_state() {
  State6 x;
  x << 0.3, -0.2, -1.5, 0.4, -0.1, 0.2, 0.25, -0.35, 0.8, 0.6, -0.9, 0.4;
  return x;
}

TEST(Quadrotor6Dof, HoverIsAnEquilibrium) {
  QuadrotorParams P;
  for (auto kin : {Kinematics::kSmallAngle, Kinematics::kFullEuler}) {
    P.kinematics = kin;
    State6 x = State6::Zero();
    x[kX] = 2.0;  // any position hovers
    x[kZ] = -5.0;
    const Input6 u(P.hover_thrust_N(), 0, 0, 0);
    // Exactly zero: g − 1·(m g)/m is computed as g − (m g / m), which rounds to 0 for these values.
    EXPECT_LT(quadrotor_derivative<double>(P, x, u).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Quadrotor6Dof, TranslationFollowsThrustAlongMinusBodyZ) {
  // Independent check: a = g·e_z − R_WB·[0 0 T]/m with R_WB built from axis rotations.
  const QuadrotorParams P;
  const State6 x = sample_state();
  const Input6 u(12.0, 0.01, -0.02, 0.003);
  const State6 dx = quadrotor_derivative<double>(P, x, u);
  const Eigen::Matrix3d R = rotation_world_from_body(x[kPhi], x[kTheta], x[kPsi]);
  const Eigen::Vector3d a = Eigen::Vector3d(0, 0, P.gravity_m_s2) - R * Eigen::Vector3d(0, 0, u[kU1]) / P.mass_kg;
  // Rounding only: values O(10), 1e-12 absolute.
  EXPECT_NEAR(dx[kVx], a.x(), 1e-12);
  EXPECT_NEAR(dx[kVy], a.y(), 1e-12);
  EXPECT_NEAR(dx[kVz], a.z(), 1e-12);
  EXPECT_EQ(dx[kX], x[kVx]);
  EXPECT_EQ(dx[kZ], x[kVz]);
}

TEST(Quadrotor6Dof, RotationalDynamicsAreEulersEquationWithRotorMomentum) {
  // I ω̇ = M − ω × (I ω + [0 0 Jr Ω]) (eq. 2.13), evaluated with Eigen's cross product.
  const QuadrotorParams P;
  const State6 x = sample_state();
  const Input6 u(10.0, 0.01, -0.02, 0.003);
  const State6 dx = quadrotor_derivative<double>(P, x, u);
  const Eigen::Vector3d w(x[kP], x[kQ], x[kR]);
  const Eigen::Vector3d I(P.Ixx_kg_m2, P.Iyy_kg_m2, P.Izz_kg_m2);
  const Eigen::Vector3d H = I.cwiseProduct(w) + Eigen::Vector3d(0, 0, P.rotor_inertia_kg_m2 * P.gyro_rotor_speed_rad_s);
  const Eigen::Vector3d wdot = (u.tail<3>() - w.cross(H)).cwiseQuotient(I);
  EXPECT_NEAR(dx[kP], wdot.x(), 1e-12);
  EXPECT_NEAR(dx[kQ], wdot.y(), 1e-12);
  EXPECT_NEAR(dx[kR], wdot.z(), 1e-12);
}

TEST(Quadrotor6Dof, KinematicsOptions) {
  QuadrotorParams P;
  const State6 x = sample_state();
  const Input6 u(10.0, 0, 0, 0);
  P.kinematics = Kinematics::kSmallAngle;
  State6 dx = quadrotor_derivative<double>(P, x, u);
  EXPECT_EQ(dx[kPhi], x[kP]);
  EXPECT_EQ(dx[kTheta], x[kQ]);
  EXPECT_EQ(dx[kPsi], x[kR]);
  // Full Euler: the inverse map (body rates from Euler rates, a different formula) must give
  // back p, q, r:  p = φ̇ − ψ̇ sθ,  q = θ̇ cφ + ψ̇ cθ sφ,  r = −θ̇ sφ + ψ̇ cθ cφ.
  P.kinematics = Kinematics::kFullEuler;
  dx = quadrotor_derivative<double>(P, x, u);
  const double ph = x[kPhi], th = x[kTheta];
  EXPECT_NEAR(dx[kPhi] - dx[kPsi] * std::sin(th), x[kP], 1e-14);
  EXPECT_NEAR(dx[kTheta] * std::cos(ph) + dx[kPsi] * std::cos(th) * std::sin(ph), x[kQ], 1e-14);
  EXPECT_NEAR(-dx[kTheta] * std::sin(ph) + dx[kPsi] * std::cos(th) * std::cos(ph), x[kR], 1e-14);
}

TEST(Quadrotor6Dof, FreeRotationConservesAngularMomentumAndEnergy) {
  // No input moments: H_B = Iω + [0 0 JrΩ] rotates in B, so |H_B| and the rotational energy
  // ½ωᵀIω are invariants, and (full Euler kinematics) the world-frame H_W = R_WB H_B is constant.
  QuadrotorParams P;
  P.kinematics = Kinematics::kFullEuler;
  State6 x = State6::Zero();
  x[kPhi] = 0.2;
  x[kTheta] = -0.3;
  x[kPsi] = 0.5;
  x[kP] = 1.5;
  x[kQ] = -2.0;
  x[kR] = 0.7;
  const Input6 u = Input6::Zero();
  const auto energy = [&](const State6& s) {
    return 0.5 * (P.Ixx_kg_m2 * s[kP] * s[kP] + P.Iyy_kg_m2 * s[kQ] * s[kQ] + P.Izz_kg_m2 * s[kR] * s[kR]);
  };
  const auto h_world = [&](const State6& s) {
    return Eigen::Vector3d(rotation_world_from_body(s[kPhi], s[kTheta], s[kPsi]) * body_angular_momentum(P, s));
  };
  const double H0 = body_angular_momentum(P, x).norm();
  const double E0 = energy(x);
  const Eigen::Vector3d Hw0 = h_world(x);
  const double h = 1e-4;
  for (int k = 0; k < 5000; ++k) {  // 0.5 s
    sim::rk4_step([&](double, const State6& s) { return quadrotor_derivative<double>(P, s, u); }, k * h, h, x);
    ASSERT_LT(std::abs(x[kTheta]), 1.2);  // stay away from gimbal lock for this initial state
  }
  // RK4 error O(h⁴) over 0.5 s with rates of a few rad/s: far below 1e-9 relative.
  EXPECT_NEAR(body_angular_momentum(P, x).norm() / H0, 1.0, 1e-9);
  EXPECT_NEAR(energy(x) / E0, 1.0, 1e-9);
  EXPECT_LT((h_world(x) - Hw0).norm() / Hw0.norm(), 1e-8);
  // Not trivially constant: the body rates changed.
  EXPECT_GT(std::abs(x[kP] - 1.5), 1e-3);
}

TEST(Quadrotor6Dof, HoverSpeedAndValidation) {
  QuadrotorParams P;
  EXPECT_NEAR(P.hover_rotor_speed_rad_s(), std::sqrt(1.03 * 9.81 / (4 * 1.4351e-5)), 1e-12);
  EXPECT_NEAR(P.hover_rotor_speed_rad_s(), 419.5, 0.1);  // SPEC.md
  EXPECT_NO_THROW(P.validate());
  P.mass_kg = 0.0;
  EXPECT_THROW(P.validate("vehicle."), InputError);
  try {
    P.validate("vehicle.");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.mass_kg"), std::string::npos) << e.what();
  }
  P = {};
  P.Iyy_kg_m2 = -1.0;
  EXPECT_THROW(P.validate(), InputError);
  P = {};
  P.rotor_inertia_kg_m2 = std::nan("");
  EXPECT_THROW(P.validate(), InputError);
  EXPECT_EQ(parse_kinematics("full-euler"), Kinematics::kFullEuler);
  EXPECT_THROW(parse_kinematics("quaternion"), InputError);
}

}  // namespace
}  // namespace quadlab::models
