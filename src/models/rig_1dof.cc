#include "quadlab/models/rig_1dof.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "quadlab/core/error.h"

namespace quadlab::models {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

void require_positive(double v, const char* field) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw InputError(fmt::format("{} must be a positive finite number, got {}", field, v));
  }
}
}  // namespace

void validate(const Rig1DofParameters& p) {
  require_positive(p.inertia_kg_m2, "inertia_kg_m2");
  require_positive(p.arm_length_m, "arm_length_m");
  require_positive(p.motor4.slope_N_per_us, "motor4 slope");
  require_positive(p.motor2.slope_N_per_us, "motor2 slope");
  if (!std::isfinite(p.motor4.intercept_N) || !std::isfinite(p.motor2.intercept_N)) {
    throw InputError("thrust-curve intercepts must be finite");
  }
}

const char* to_string(Rig1DofVariant v) {
  switch (v) {
    case Rig1DofVariant::kAsPublished: return "as_published";
    case Rig1DofVariant::kPhysical: return "physical";
    case Rig1DofVariant::kPhysicalDegrees: return "physical_deg";
    case Rig1DofVariant::kAppendixA: return "appendix_a";
  }
  return "?";
}

lti::StateSpace rig_linear_model(const Rig1DofParameters& p, Rig1DofVariant v) {
  validate(p);
  const double k4 = p.motor4.slope_N_per_us, k2 = p.motor2.slope_N_per_us;
  double scale = 1.0;  // B row 2 = scale · [k4, −k2] / Jx
  switch (v) {
    case Rig1DofVariant::kAsPublished: scale = 1e3 * p.arm_length_m; break;  // k in mN/µs
    case Rig1DofVariant::kPhysical: scale = p.arm_length_m; break;
    case Rig1DofVariant::kPhysicalDegrees: scale = kDegPerRad * p.arm_length_m; break;
    case Rig1DofVariant::kAppendixA: scale = 1e3; break;  // 1*K1/Jx: l replaced by 1
  }
  Matrix A(2, 2), B(2, 2), C(1, 2), D = Matrix::Zero(1, 2);
  A << 0, 1, 0, 0;
  B << 0, 0, scale * k4 / p.inertia_kg_m2, -scale * k2 / p.inertia_kg_m2;
  C << 1, 0;
  return lti::StateSpace(A, B, C, D);
}

double imbalance_torque_N_m(const Rig1DofParameters& p, double signal_us) {
  return p.arm_length_m * (p.motor4.thrust_N(signal_us) - p.motor2.thrust_N(signal_us));
}

double rig_commanded_thrust_N(const ThrustLine& m, const RigPlantOptions& o, double signal_us) {
  if (o.affine_thrust) return std::max(0.0, m.thrust_N(signal_us));
  return m.slope_N_per_us * (signal_us - o.base_signal_us);
}

RigState rig_dynamics(const Rig1DofParameters& p, const RigPlantOptions& o, const RigState& x,
                      const Eigen::Vector2d& pwm_us, double disturbance_N_m) {
  return rig_dynamics_from_thrust(rig_coefficients(p, o), x,
                                  rig_commanded_thrust_N(p.motor4, o, pwm_us(0)),
                                  rig_commanded_thrust_N(p.motor2, o, pwm_us(1)), disturbance_N_m);
}

RigDynamicsCoefficients rig_coefficients(const Rig1DofParameters& p, const RigPlantOptions& o) {
  RigDynamicsCoefficients k;
  k.arm_over_inertia = p.arm_length_m / p.inertia_kg_m2;
  k.friction_over_inertia = o.friction ? o.viscous_friction_N_m_s_per_rad / p.inertia_kg_m2 : 0.0;
  k.inv_inertia = 1.0 / p.inertia_kg_m2;
  k.motor_lag = o.motor_lag;
  k.inv_motor_tau = o.motor_lag ? 1.0 / o.motor_time_constant_s : 0.0;
  return k;
}

RigState rig_rest_state(const Rig1DofParameters& p, const RigPlantOptions& o,
                        const Eigen::Vector2d& pwm_us) {
  RigState x;
  x << 0.0, 0.0, rig_commanded_thrust_N(p.motor4, o, pwm_us(0)),
      rig_commanded_thrust_N(p.motor2, o, pwm_us(1));
  return x;
}

Mpu6050::Mpu6050(const Mpu6050Options& o) : o_(o), rng_(o.seed) {}

void Mpu6050::reset() {
  rng_.seed(o_.seed);
  normal_.reset();
  angle_deg_ = 0.0;
}

RigMeasurement Mpu6050::read(double angle_rad, double rate_rad_s, double dt_s) {
  if (!o_.enabled) return {angle_rad * kDegPerRad, rate_rad_s * kDegPerRad};
  // Accelerometer [g]: gravity in the sensor frame, plus bias and noise.
  double ax = -std::sin(angle_rad) + o_.accel_bias_g + o_.accel_noise_g * normal_(rng_);
  double ay = o_.accel_noise_g * normal_(rng_);
  double az = std::cos(angle_rad) + o_.accel_noise_g * normal_(rng_);
  double gyro = rate_rad_s * kDegPerRad + o_.gyro_bias_deg_s + o_.gyro_noise_deg_s * normal_(rng_);
  if (o_.quantize) {
    auto lsb = [](double v, double per_unit) {
      return std::clamp(std::round(v * per_unit), -32768.0, 32767.0) / per_unit;
    };
    ax = lsb(ax, 16384.0);
    ay = lsb(ay, 16384.0);
    az = lsb(az, 16384.0);
    gyro = lsb(gyro, 131.0);
  }
  const double acc_angle_deg = std::atan(-ax / std::sqrt(ay * ay + az * az)) * kDegPerRad;
  angle_deg_ = o_.gyro_weight * (angle_deg_ + gyro * dt_s) + (1.0 - o_.gyro_weight) * acc_angle_deg;
  return {angle_deg_, gyro};
}

}  // namespace quadlab::models
