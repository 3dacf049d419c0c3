// Sampled-data loop of the 1-DOF rig (rig-1dof study; see the header).
#include "quadlab/sim/rig_sampled_loop.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "quadlab/core/error.h"
#include "quadlab/sim/integrators.h"

namespace quadlab::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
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

}  // namespace quadlab::sim
