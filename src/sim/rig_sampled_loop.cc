// Sampled-data loop of the 1-DOF rig (rig-1dof study; see the header).
#include "quadlab/sim/rig_sampled_loop.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "quadlab/core/error.h"

namespace quadlab::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

// The plant over one control period: `substeps` RK4 steps of models::rig_dynamics_from_thrust
// with the commanded thrusts c4, c2 held. Written out on scalars so that the four stages of the
// angle/rate pair and of the two thrust states are independent chains the CPU overlaps, with the
// motor-lag switch and the "no disturbance" case decided once per period — but in exactly the
// operation order of sim::rk4_step over that function (x + (h/2)·k1, …, x + h/6·(((k1 + 2k2) +
// 2k3) + k4)), so the results are bit-for-bit those of the generic integrator
// (rig_sampled_loop_reference_test.cc checks it).
template <bool kLag>
void integrate_period(const models::RigDynamicsCoefficients& k, double c4, double c2,
                      const std::vector<TorquePulse>& disturbances, double t, double h, long substeps,
                      models::RigState& x) {
  const double a = k.arm_over_inertia, fr = k.friction_over_inertia, ij = k.inv_inertia,
               it = k.inv_motor_tau;
  const double hh = 0.5 * h, h6 = h / 6.0;
  auto torque = [&](double tt) {
    double dist = 0.0;
    for (const auto& d : disturbances) {
      if (tt >= d.start_s && tt < d.start_s + d.duration_s) dist += d.torque_N_m;
    }
    return ij * dist;
  };
  const bool none = disturbances.empty();
  const double zero_torque = ij * 0.0;
  double x0 = x(0), x1 = x(1), x2 = x(2), x3 = x(3);
  for (long s = 0; s < substeps; ++s) {
    const double ts = t + static_cast<double>(s) * h;
    const double w1 = none ? zero_torque : torque(ts);
    const double w2 = none ? zero_torque : torque(ts + 0.5 * h);
    const double w4 = none ? zero_torque : torque(ts + h);
    // stage 1
    const double f4a = kLag ? x2 : c4, f2a = kLag ? x3 : c2;
    const double k1_0 = x1;
    const double k1_1 = a * (f4a - f2a) - fr * x1 + w1;
    const double k1_2 = kLag ? (c4 - x2) * it : 0.0;
    const double k1_3 = kLag ? (c2 - x3) * it : 0.0;
    // stage 2
    const double y1 = x1 + hh * k1_1, y2 = x2 + hh * k1_2, y3 = x3 + hh * k1_3;
    const double f4b = kLag ? y2 : c4, f2b = kLag ? y3 : c2;
    const double k2_0 = y1;
    const double k2_1 = a * (f4b - f2b) - fr * y1 + w2;
    const double k2_2 = kLag ? (c4 - y2) * it : 0.0;
    const double k2_3 = kLag ? (c2 - y3) * it : 0.0;
    // stage 3
    const double z1 = x1 + hh * k2_1, z2 = x2 + hh * k2_2, z3 = x3 + hh * k2_3;
    const double f4c = kLag ? z2 : c4, f2c = kLag ? z3 : c2;
    const double k3_0 = z1;
    const double k3_1 = a * (f4c - f2c) - fr * z1 + w2;
    const double k3_2 = kLag ? (c4 - z2) * it : 0.0;
    const double k3_3 = kLag ? (c2 - z3) * it : 0.0;
    // stage 4
    const double v1 = x1 + h * k3_1, v2 = x2 + h * k3_2, v3 = x3 + h * k3_3;
    const double f4d = kLag ? v2 : c4, f2d = kLag ? v3 : c2;
    const double k4_0 = v1;
    const double k4_1 = a * (f4d - f2d) - fr * v1 + w4;
    const double k4_2 = kLag ? (c4 - v2) * it : 0.0;
    const double k4_3 = kLag ? (c2 - v3) * it : 0.0;
    x0 += h6 * (((k1_0 + 2.0 * k2_0) + 2.0 * k3_0) + k4_0);
    x1 += h6 * (((k1_1 + 2.0 * k2_1) + 2.0 * k3_1) + k4_1);
    x2 += h6 * (((k1_2 + 2.0 * k2_2) + 2.0 * k3_2) + k4_2);
    x3 += h6 * (((k1_3 + 2.0 * k2_3) + 2.0 * k3_3) + k4_3);
  }
  x << x0, x1, x2, x3;
}

}  // namespace

StateFeedbackLaw::StateFeedbackLaw(const Eigen::Matrix2d& K, const Eigen::Vector2d& k_r,
                                   double base_us)
    : K_(K), k_r_(k_r), base_us_(base_us) {}

Eigen::Vector2d StateFeedbackLaw::update(double r_deg, const models::RigMeasurement& m, double) {
  const Eigen::Vector2d x(m.angle_deg, m.rate_deg_s);
  return Eigen::Vector2d::Constant(base_us_) - K_ * x + k_r_ * r_deg;
}

IntegralStateFeedbackLaw::IntegralStateFeedbackLaw(const Eigen::Matrix2d& K,
                                                   const Eigen::Vector2d& K_i,
                                                   const Eigen::Vector2d& k_r, double base_us,
                                                   Eigen::Vector2d limits_us)
    : K_(K), K_i_(K_i), k_r_(k_r), base_us_(base_us), limits_us_(limits_us) {}

Eigen::Vector2d IntegralStateFeedbackLaw::update(double r_deg, const models::RigMeasurement& m,
                                                 double dt_s) {
  const Eigen::Vector2d x(m.angle_deg, m.rate_deg_s);
  const Eigen::Vector2d u = Eigen::Vector2d::Constant(base_us_) - K_ * x - K_i_ * z_ + k_r_ * r_deg;
  const bool limited = limits_us_(0) < limits_us_(1);
  const bool saturated = limited && ((u.array() < limits_us_(0)).any() || (u.array() > limits_us_(1)).any());
  if (!saturated) z_ += dt_s * (r_deg - m.angle_deg);
  return u;
}

PidLaw::PidLaw(double kp, double ki, double kd, double base_us)
    : kp_(kp), ki_(ki), kd_(kd), base_us_(base_us) {}

Eigen::Vector2d PidLaw::update(double r_deg, const models::RigMeasurement& m, double dt_s) {
  const double e = m.angle_deg - r_deg;
  integral_ += ki_ * e;
  const double d = dt_s > 0.0 ? kd_ * (e - previous_error_) / dt_s : 0.0;
  previous_error_ = e;
  const double u = kp_ * e + integral_ + d;
  return Eigen::Vector2d(base_us_ - u, base_us_ + u);
}

double RigReference::at(double t_s) const {
  std::size_t i = 0;
  while (i < switch_times_s.size() && t_s > switch_times_s[i]) ++i;
  return values_deg[i];
}

RigReference step_reference(double amplitude_deg, double time_s) {
  RigReference r;
  r.switch_times_s = {time_s};
  r.values_deg = {0.0, amplitude_deg};
  // A step at 0 applies from the first sample.
  if (time_s <= 0.0) r.switch_times_s = {-1.0};
  return r;
}

RigReference firmware_schedule(double a) {
  RigReference r;
  r.switch_times_s = {7, 15, 25, 30, 40, 45, 55};
  r.values_deg = {0, a, 0, a, 0, a, 0, a};
  return r;
}

RigReference impulse_reference(double amplitude_deg, double time_s) {
  RigReference r;
  r.values_deg = {0.0};
  r.pulse_time_s = time_s;
  r.pulse_deg = amplitude_deg;
  return r;
}

RigTrace simulate_rig(const models::Rig1DofParameters& p, const models::RigPlantOptions& plant,
                      const models::Mpu6050Options& imu_options, RigLaw& law,
                      const RigReference& r, const RigLoopOptions& o) {
  RigTrace tr;
  simulate_rig(p, plant, imu_options, law, r, o, tr);
  return tr;
}

void simulate_rig(const models::Rig1DofParameters& p, const models::RigPlantOptions& plant,
                  const models::Mpu6050Options& imu_options, RigLaw& law, const RigReference& r,
                  const RigLoopOptions& o, RigTrace& tr) {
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

  for (Vector* v : {&tr.t_s, &tr.reference_deg, &tr.angle_deg, &tr.rate_deg_s,
                    &tr.measured_angle_deg, &tr.measured_rate_deg_s, &tr.pwm4_us, &tr.pwm2_us,
                    &tr.command4_us, &tr.command2_us}) {
    if (v->size() != n) v->resize(n);  // a reused trace of the same length keeps its storage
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
    if (coef.motor_lag) {
      integrate_period<true>(coef, c4, c2, o.disturbances, t, h, substeps, x);
    } else {
      integrate_period<false>(coef, c4, c2, o.disturbances, t, h, substeps, x);
    }
  }
}

}  // namespace quadlab::sim
