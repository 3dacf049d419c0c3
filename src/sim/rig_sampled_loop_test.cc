#include "quadlab/sim/rig_sampled_loop.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadlab/core/error.h"
#include "quadlab/lti/c2d.h"
#include "quadlab/lti/response.h"

namespace quadlab::sim {
namespace {

models::Rig1DofParameters thesis() {
  models::Rig1DofParameters p;
  p.inertia_kg_m2 = 0.01368508;
  p.arm_length_m = 0.21;
  p.motor4 = {4.026559090909073e-3, -4.7910702272727};
  p.motor2 = {4.673127272727251e-3, -5.511436363636337};
  return p;
}

Eigen::Matrix2d thesis_K() {
  Eigen::Matrix2d K;
  K << 1.796473, 0.183891, -2.084943, -0.213420;
  return K;
}

struct AllOff {
  models::RigPlantOptions plant;
  models::Mpu6050Options imu;
  RigLoopOptions loop;
  AllOff() {
    plant.affine_thrust = false;
    plant.motor_lag = false;
    plant.friction = false;
    imu.enabled = false;
    loop.saturation = false;
    loop.pwm_quantization = false;
    loop.computation_delay = false;
    loop.duration_s = 3.0;
  }
};

// With every effect off the sampled loop is the ZOH discretization of the physical plant (in the
// firmware's degrees) closed with u = −Kx + k_r r: x[k+1] = (Ad − Bd K)x[k] + Bd k_r r[k].
// RK4 with h = 1 ms on a double integrator with piecewise-constant input is exact up to rounding
// (the solution is a quadratic polynomial in t on each step), so 1e-9 deg is ample.
TEST(RigSampledLoop, AllEffectsOffEqualsLinearDiscreteClosedLoop) {
  AllOff a;
  const Eigen::Matrix2d K = thesis_K();
  const Eigen::Vector2d kr = K.col(0);
  StateFeedbackLaw law(K, kr, 1300.0);
  const auto r = step_reference(25.0, 0.0);
  const RigTrace tr = simulate_rig(thesis(), a.plant, a.imu, law, r, a.loop);

  const auto plant = models::rig_linear_model(thesis(), models::Rig1DofVariant::kPhysicalDegrees);
  const auto d = lti::c2d(plant, 0.01, lti::Discretization::kZoh);
  const Matrix Acl = d.A() - d.B() * K;
  const Matrix Bcl = d.B() * kr;
  const lti::StateSpace cl(Acl, Bcl, d.C(), Matrix::Zero(1, 1), 0.01);
  const Matrix u = Matrix::Constant(1, tr.t_s.size(), 25.0);
  const auto y = lti::lsim(cl, u, tr.t_s);
  ASSERT_EQ(y.y.cols(), tr.angle_deg.size());
  double worst = 0.0;
  for (Eigen::Index k = 0; k < tr.angle_deg.size(); ++k) {
    worst = std::max(worst, std::abs(y.y(0, k) - tr.angle_deg(k)));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(tr.angle_deg.maxCoeff(), 30.0);  // the thesis gain overshoots on the physical plant
}

TEST(RigSampledLoop, SaturationQuantizationAndDelay) {
  AllOff a;
  a.loop.saturation = true;
  a.loop.pwm_quantization = true;
  StateFeedbackLaw law(thesis_K(), thesis_K().col(0), 1300.0);
  const RigTrace tr = simulate_rig(thesis(), a.plant, a.imu, law, step_reference(90.0, 0.0), a.loop);
  for (Eigen::Index k = 0; k < tr.pwm4_us.size(); ++k) {
    EXPECT_GE(tr.pwm4_us(k), 1200.0);
    EXPECT_LE(tr.pwm4_us(k), 1400.0);
    EXPECT_EQ(tr.pwm2_us(k), std::trunc(tr.pwm2_us(k)));
  }
  EXPECT_GT(tr.command4_us(0), 1400.0);  // 1.796·90 µs over the base: saturated
  // One sample of delay: the first control sample still applies the base signal.
  a.loop.computation_delay = true;
  const RigTrace td = simulate_rig(thesis(), a.plant, a.imu, law, step_reference(90.0, 0.0), a.loop);
  EXPECT_EQ(td.pwm4_us(0), 1300.0);
  EXPECT_EQ(td.pwm4_us(1), tr.pwm4_us(0));
}

TEST(RigSampledLoop, ImbalanceGivesSteadyOffsetThatIntegralActionRemoves) {
  AllOff a;
  a.plant.affine_thrust = true;
  a.loop.duration_s = 20.0;
  StateFeedbackLaw law(thesis_K(), thesis_K().col(0), 1300.0);
  const RigTrace tr = simulate_rig(thesis(), a.plant, a.imu, law, step_reference(0.0, 0.0), a.loop);
  // Offset = (180/π)·τ/Jx / (b·K(:,0)) with b the physical-degree input row ≈ −7.08°.
  const auto pd = models::rig_linear_model(thesis(), models::Rig1DofVariant::kPhysicalDegrees);
  const double stiff = (pd.B().row(1) * thesis_K().col(0))(0);
  const double expected = 180.0 / M_PI * models::imbalance_torque_N_m(thesis(), 1300.0) /
                          0.01368508 / stiff;
  EXPECT_NEAR(tr.angle_deg(tr.angle_deg.size() - 1), expected, 1e-3);
  EXPECT_NEAR(expected, -7.08, 0.01);
  Eigen::Vector2d Ki(-0.5, 0.6);  // any stabilizing integral gain of the right sign
  IntegralStateFeedbackLaw lqi(thesis_K(), Ki, thesis_K().col(0), 1300.0);
  const RigTrace ti = simulate_rig(thesis(), a.plant, a.imu, lqi, step_reference(0.0, 0.0), a.loop);
  EXPECT_NEAR(ti.angle_deg(ti.angle_deg.size() - 1), 0.0, 0.05);
}

TEST(RigSampledLoop, ReferencesAndBadOptions) {
  const auto s = firmware_schedule();
  EXPECT_EQ(s.at(7.0), 0.0);
  EXPECT_EQ(s.at(7.01), 25.0);
  EXPECT_EQ(s.at(15.0), 25.0);
  EXPECT_EQ(s.at(15.01), 0.0);
  EXPECT_EQ(s.at(59.0), 25.0);
  AllOff a;
  StateFeedbackLaw law(thesis_K(), thesis_K().col(0), 1300.0);
  a.loop.control_period_s = 0.0;
  EXPECT_THROW(simulate_rig(thesis(), a.plant, a.imu, law, s, a.loop), InputError);
  a.loop.control_period_s = 0.01;
  a.loop.plant_step_s = 0.003;
  EXPECT_THROW(simulate_rig(thesis(), a.plant, a.imu, law, s, a.loop), InputError);
  // the pulse reference lasts one control sample
  a.loop.plant_step_s = 0.001;
  a.loop.duration_s = 0.5;
  const RigTrace tr =
      simulate_rig(thesis(), a.plant, a.imu, law, impulse_reference(25.0, 0.2), a.loop);
  EXPECT_EQ(tr.reference_deg(20), 25.0);
  EXPECT_EQ(tr.reference_deg(19), 0.0);
  EXPECT_EQ(tr.reference_deg(21), 0.0);
}

}  // namespace
}  // namespace quadlab::sim
