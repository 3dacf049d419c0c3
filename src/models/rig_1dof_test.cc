#include "quadlab/models/rig_1dof.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadlab/core/error.h"

namespace quadlab::models {
namespace {

// Thesis 000: polyfit of Quadros 5/6 (mN → N), Jx of eq. 2.29, l = 0.21 m.
Rig1DofParameters thesis() {
  Rig1DofParameters p;
  p.inertia_kg_m2 = 0.01368508;
  p.arm_length_m = 0.21;
  p.motor4 = {4.026559090909073e-3, -4.7910702272727};
  p.motor2 = {4.673127272727251e-3, -5.511436363636337};
  return p;
}

TEST(Rig1Dof, Eq38AsPublishedReproducesThesisB) {
  const auto sys = rig_linear_model(thesis(), Rig1DofVariant::kAsPublished);
  // SPEC.md: 61.78827 / −71.70997 (printed to 7 significant digits; 5e-6 absolute)
  EXPECT_NEAR(sys.B()(1, 0), 61.78827, 5e-5);
  EXPECT_NEAR(sys.B()(1, 1), -71.70997, 5e-5);
  EXPECT_EQ(sys.B()(0, 0), 0.0);
  EXPECT_EQ(sys.A()(0, 1), 1.0);
  EXPECT_EQ(sys.A()(1, 1), 0.0);
}

TEST(Rig1Dof, PhysicalVariantsDifferByUnitsOnly) {
  const auto pub = rig_linear_model(thesis(), Rig1DofVariant::kAsPublished);
  const auto phys = rig_linear_model(thesis(), Rig1DofVariant::kPhysical);
  const auto deg = rig_linear_model(thesis(), Rig1DofVariant::kPhysicalDegrees);
  const auto appA = rig_linear_model(thesis(), Rig1DofVariant::kAppendixA);
  EXPECT_NEAR(phys.B()(1, 0), pub.B()(1, 0) * 1e-3, 1e-15);
  EXPECT_NEAR(deg.B()(1, 0), phys.B()(1, 0) * 180.0 / M_PI, 1e-13);
  // "the input gain is 17.45 times smaller" (SPEC.md)
  EXPECT_NEAR(pub.B()(1, 0) / deg.B()(1, 0), 1000.0 * M_PI / 180.0, 1e-10);
  EXPECT_NEAR(pub.B()(1, 0) / deg.B()(1, 0), 17.4533, 1e-4);
  EXPECT_NEAR(appA.B()(1, 0), pub.B()(1, 0) / 0.21, 1e-9);
}

TEST(Rig1Dof, ImbalanceTorqueAtBase) {
  // F4(1300) − F2(1300) = 443.457 − 563.629 mN; × 0.21 m
  const double tau = imbalance_torque_N_m(thesis(), 1300.0);
  EXPECT_NEAR(tau, 0.21 * ((4.026559090909073 * 1300 - 4791.0702272727) -
                           (4.673127272727251 * 1300 - 5511.436363636337)) * 1e-3, 1e-12);
  EXPECT_NEAR(tau, -0.025236, 1e-6);
}

TEST(Rig1Dof, DynamicsMatchLinearModelWithEffectsOff) {
  RigPlantOptions o;
  o.affine_thrust = false;
  o.motor_lag = false;
  o.friction = false;
  const auto phys = rig_linear_model(thesis(), Rig1DofVariant::kPhysical);
  RigState x;
  x << 0.1, -0.2, 0, 0;
  const Eigen::Vector2d pwm(1310.0, 1295.0);
  const RigState dx = rig_dynamics(thesis(), o, x, pwm, 0.0);
  const Eigen::Vector2d dev = pwm.array() - 1300.0;
  const Eigen::Vector2d lin = phys.A() * x.head<2>() + phys.B() * dev;
  EXPECT_NEAR(dx(0), lin(0), 1e-15);
  EXPECT_NEAR(dx(1), lin(1), 1e-13);
}

TEST(Rig1Dof, MotorLagAndFriction) {
  RigPlantOptions o;
  o.motor_time_constant_s = 0.05;
  o.viscous_friction_N_m_s_per_rad = 0.01;
  RigState x;
  x << 0, 1.0, 0.4, 0.5;
  const RigState dx = rig_dynamics(thesis(), o, x, Eigen::Vector2d(1300, 1300), 0.0);
  EXPECT_NEAR(dx(2), (thesis().motor4.thrust_N(1300) - 0.4) / 0.05, 1e-12);
  EXPECT_NEAR(dx(1), (0.21 * (0.4 - 0.5) - 0.01 * 1.0) / 0.01368508, 1e-12);
  // thrust never negative with the affine curve
  EXPECT_EQ(rig_commanded_thrust_N(thesis().motor4, o, 1000.0), 0.0);
}

TEST(Rig1Dof, Mpu6050IdealAndQuantized) {
  Mpu6050Options off;
  off.enabled = false;
  Mpu6050 ideal(off);
  const auto m = ideal.read(0.1, 0.2, 0.01);
  EXPECT_NEAR(m.angle_deg, 0.1 * 180 / M_PI, 1e-12);
  EXPECT_NEAR(m.rate_deg_s, 0.2 * 180 / M_PI, 1e-12);
  // Noise-free, quantized: gyro at one LSB resolution, filter converges to the tilt.
  Mpu6050Options q;
  q.accel_noise_g = 0;
  q.gyro_noise_deg_s = 0;
  Mpu6050 s(q);
  s.reset();
  RigMeasurement last;
  for (int k = 0; k < 2000; ++k) last = s.read(10.0 * M_PI / 180.0, 0.0, 0.01);
  EXPECT_NEAR(last.angle_deg, 10.0, 0.01);  // accel LSB 1/16384 g ≈ 0.0035°
  const auto g = s.read(0.0, 1.0 * M_PI / 180.0 + 0.3 / 131.0 * M_PI / 180.0, 0.01);
  EXPECT_NEAR(g.rate_deg_s * 131.0, std::round(g.rate_deg_s * 131.0), 1e-9);
  EXPECT_NEAR(g.rate_deg_s, 131.0 / 131.0, 1.0 / 131.0);
  // Gyro bias uncorrected: the filter settles at bias·dt·w/(1 − w) of offset.
  Mpu6050Options b = q;
  b.quantize = false;
  b.gyro_bias_deg_s = 0.5;
  Mpu6050 sb(b);
  for (int k = 0; k < 3000; ++k) last = sb.read(0.0, 0.0, 0.01);
  EXPECT_NEAR(last.angle_deg, 0.5 * 0.01 * 0.98 / 0.02, 1e-6);
}

TEST(Rig1Dof, RejectsBadParameters) {
  auto p = thesis();
  p.inertia_kg_m2 = -1;
  EXPECT_THROW(rig_linear_model(p, Rig1DofVariant::kPhysical), InputError);
  p = thesis();
  p.arm_length_m = 0;
  EXPECT_THROW(validate(p), InputError);
}

}  // namespace
}  // namespace quadlab::models
