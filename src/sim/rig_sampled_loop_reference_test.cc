// The sampled-data loop against a frozen copy of its first implementation (commit e5ef8f0, the
// straightforward Eigen RK4 over rig_dynamics_from_thrust): the optimized simulate_rig must give
// the same trace, bit for bit, with every effect on, with disturbances, delay and each law.
// Bitwise (not a tolerance): the synthetic log and results.json are regenerated from this loop and
// must not change (tests/…: RigSyntheticLog).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "quadlab/core/error.h"
#include "quadlab/sim/integrators.h"
#include "quadlab/sim/rig_sampled_loop.h"

namespace quadlab::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

RigTrace reference_simulate_rig(const models::Rig1DofParameters& p, const models::RigPlantOptions& plant,
                      const models::Mpu6050Options& imu_options, RigLaw& law,
                      const RigReference& r, const RigLoopOptions& o) {
  models::validate(p);
  if (!(o.control_period_s > 0.0) || !std::isfinite(o.control_period_s)) {
    throw InputError(fmt::format("the control period must be positive, got {} s", o.control_period_s));
  }
  if (!(o.plant_step_s > 0.0) || !std::isfinite(o.plant_step_s)) {
    throw InputError(fmt::format("the plant step must be positive, got {} s", o.plant_step_s));
  }
  const double ratio = o.control_period_s / o.plant_step_s;
  const auto substeps = static_cast<long>(std::llround(ratio));
  if (substeps < 1 || std::abs(ratio - static_cast<double>(substeps)) > 1e-9 * ratio) {
    throw InputError(fmt::format("the plant step {} s must divide the control period {} s",
                                 o.plant_step_s, o.control_period_s));
  }
  if (!(o.duration_s > 0.0) || !std::isfinite(o.duration_s) ||
      o.duration_s / o.control_period_s > 1e8) {
    throw InputError(fmt::format("the simulated duration must be positive, got {} s", o.duration_s));
  }
  if (o.saturation && !(o.pwm_min_us < o.pwm_max_us)) {
    throw InputError("the PWM saturation limits must satisfy min < max");
  }
  if (plant.motor_lag && !(plant.motor_time_constant_s > 0.0)) {
    throw InputError("the motor time constant must be positive");
  }
  const double h = o.control_period_s / static_cast<double>(substeps);
  const auto n = static_cast<Eigen::Index>(std::floor(o.duration_s / o.control_period_s + 1e-9)) + 1;

  RigTrace tr;
  for (Vector* v : {&tr.t_s, &tr.reference_deg, &tr.angle_deg, &tr.rate_deg_s,
                    &tr.measured_angle_deg, &tr.measured_rate_deg_s, &tr.pwm4_us, &tr.pwm2_us,
                    &tr.command4_us, &tr.command2_us}) {
    v->resize(n);
  }
  models::Mpu6050 imu(imu_options);
  imu.reset();
  law.reset();
  const Eigen::Vector2d base = Eigen::Vector2d::Constant(o.base_signal_us);
  models::RigState x = models::rig_rest_state(p, plant, base);
  x(0) = o.initial_angle_deg / kDegPerRad;
  Eigen::Vector2d applied = base;   // signals on the motors
  Eigen::Vector2d pending = base;   // the delayed command
  bool pulse_done = !std::isfinite(r.pulse_time_s);
  const models::RigDynamicsCoefficients coef = models::rig_coefficients(p, plant);

  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * o.control_period_s;
    double ref = r.at(t);
    if (!pulse_done && t >= r.pulse_time_s - 1e-12) {
      ref += r.pulse_deg;
      pulse_done = true;
    }
    const models::RigMeasurement m = imu.read(x(0), x(1), o.control_period_s);
    const Eigen::Vector2d cmd = law.update(ref, m, o.control_period_s);
    Eigen::Vector2d out = cmd;
    if (o.saturation) out = out.cwiseMax(o.pwm_min_us).cwiseMin(o.pwm_max_us);
    if (o.pwm_quantization) out = Eigen::Vector2d(std::trunc(out(0)), std::trunc(out(1)));
    if (o.computation_delay) {
      applied = pending;
      pending = out;
    } else {
      applied = out;
    }
    tr.t_s(k) = t;
    tr.reference_deg(k) = ref;
    tr.angle_deg(k) = x(0) * kDegPerRad;
    tr.rate_deg_s(k) = x(1) * kDegPerRad;
    tr.measured_angle_deg(k) = m.angle_deg;
    tr.measured_rate_deg_s(k) = m.rate_deg_s;
    tr.pwm4_us(k) = applied(0);
    tr.pwm2_us(k) = applied(1);
    tr.command4_us(k) = cmd(0);
    tr.command2_us(k) = cmd(1);
    if (k + 1 == n) break;
    // The signals are held (ZOH) over the period, so the commanded thrusts are too.
    const double c4 = models::rig_commanded_thrust_N(p.motor4, plant, applied(0));
    const double c2 = models::rig_commanded_thrust_N(p.motor2, plant, applied(1));
    auto f = [&](double tt, const models::RigState& xx) {
      double dist = 0.0;
      for (const auto& d : o.disturbances) {
        if (tt >= d.start_s && tt < d.start_s + d.duration_s) dist += d.torque_N_m;
      }
      return models::rig_dynamics_from_thrust(coef, xx, c4, c2, dist);
    };
    for (long s = 0; s < substeps; ++s) rk4_step(f, t + static_cast<double>(s) * h, h, x);
  }
  return tr;
}


models::Rig1DofParameters thesis() {
  models::Rig1DofParameters p;
  p.inertia_kg_m2 = 0.01368508;
  p.arm_length_m = 0.21;
  p.motor4 = {4.026559090909073e-3, -4.7910702272727};
  p.motor2 = {4.673127272727251e-3, -5.511436363636337};
  return p;
}

void expect_identical(const RigTrace& a, const RigTrace& b) {
  const Vector RigTrace::*cols[] = {&RigTrace::t_s, &RigTrace::reference_deg, &RigTrace::angle_deg,
                                    &RigTrace::rate_deg_s, &RigTrace::measured_angle_deg,
                                    &RigTrace::measured_rate_deg_s, &RigTrace::pwm4_us, &RigTrace::pwm2_us,
                                    &RigTrace::command4_us, &RigTrace::command2_us};
  int c = 0;
  for (auto m : cols) {
    ASSERT_EQ((a.*m).size(), (b.*m).size()) << "column " << c;
    for (Eigen::Index i = 0; i < (a.*m).size(); ++i) {
      // bitwise: identical doubles (NaN never occurs here)
      ASSERT_EQ((a.*m)(i), (b.*m)(i)) << "column " << c << " sample " << i;
    }
    ++c;
  }
}

struct Case {
  models::RigPlantOptions plant;
  models::Mpu6050Options imu;
  RigLoopOptions loop;
};

Case all_on() {
  Case c;
  c.imu.gyro_bias_deg_s = 0.5;
  c.loop.duration_s = 20.0;
  c.loop.computation_delay = true;
  return c;
}

TEST(RigLoopReference, ThesisLawScheduleAllEffects) {
  Case c = all_on();
  Eigen::Matrix2d K;
  K << 1.796473, 0.183891, -2.084943, -0.213420;
  StateFeedbackLaw a(K, K.col(0), 1300.0), b(K, K.col(0), 1300.0);
  const auto ref = firmware_schedule(25.0);
  const RigTrace expected = reference_simulate_rig(thesis(), c.plant, c.imu, b, ref, c.loop);
  expect_identical(simulate_rig(thesis(), c.plant, c.imu, a, ref, c.loop), expected);
  // The output-argument overload, into a trace of another length and then reused.
  RigTrace reused;
  RigLoopOptions shorter = c.loop;
  shorter.duration_s = 2.0;
  simulate_rig(thesis(), c.plant, c.imu, a, ref, shorter, reused);
  EXPECT_EQ(reused.t_s.size(), 201);
  simulate_rig(thesis(), c.plant, c.imu, a, ref, c.loop, reused);
  expect_identical(reused, expected);
  const double* storage = reused.angle_deg.data();
  simulate_rig(thesis(), c.plant, c.imu, a, ref, c.loop, reused);
  EXPECT_EQ(reused.angle_deg.data(), storage);  // no reallocation
  expect_identical(reused, expected);
}

TEST(RigLoopReference, DisturbancesEdgesInsideStepsAndPid) {
  Case c = all_on();
  c.loop.duration_s = 6.0;
  // edges that fall inside RK4 steps and inside stages (0.0005 s = half a plant step)
  c.loop.disturbances = {{1.0005, 0.2003, 0.05}, {3.00025, 0.5, -0.04}, {3.1, 0.1, 0.02}};
  PidLaw a(3.5, 0.001, 2.3, 1300.0), b(3.5, 0.001, 2.3, 1300.0);
  const auto ref = step_reference(10.0, 0.5);
  expect_identical(simulate_rig(thesis(), c.plant, c.imu, a, ref, c.loop),
                   reference_simulate_rig(thesis(), c.plant, c.imu, b, ref, c.loop));
}

TEST(RigLoopReference, EffectsOffNoLagNoFrictionIntegralLawImpulse) {
  Case c;
  c.plant.affine_thrust = false;
  c.plant.motor_lag = false;
  c.plant.friction = false;
  c.imu.enabled = false;
  c.loop.saturation = false;
  c.loop.pwm_quantization = false;
  c.loop.duration_s = 3.0;
  c.loop.plant_step_s = 0.0025;
  Eigen::Matrix2d K;
  K << 20.0, 2.0, -23.0, -2.3;
  IntegralStateFeedbackLaw a(K, Eigen::Vector2d(-30.0, 35.0), K.col(0), 1300.0),
      b(K, Eigen::Vector2d(-30.0, 35.0), K.col(0), 1300.0);
  const auto ref = impulse_reference(25.0, 0.2);
  expect_identical(simulate_rig(thesis(), c.plant, c.imu, a, ref, c.loop),
                   reference_simulate_rig(thesis(), c.plant, c.imu, b, ref, c.loop));
  // lag on, friction off, initial angle, no delay
  c.plant.motor_lag = true;
  c.plant.affine_thrust = true;
  c.loop.initial_angle_deg = -5.0;
  c.loop.saturation = true;
  expect_identical(simulate_rig(thesis(), c.plant, c.imu, a, ref, c.loop),
                   reference_simulate_rig(thesis(), c.plant, c.imu, b, ref, c.loop));
}

}  // namespace
}  // namespace quadlab::sim
