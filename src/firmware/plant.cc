#include "quadlab/firmware/plant.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "quadlab/core/error.h"
#include "quadlab/sim/integrators.h"

namespace quadlab::firmware {

LinearRigPlant::LinearRigPlant(const Eigen::Matrix2d& A, const Eigen::Matrix2d& B_per_us,
                               const Eigen::Vector2d& u0_us, double disturbance_rad_s2)
    : A_(A), B_(B_per_us), u0_(u0_us), d_(disturbance_rad_s2) {
  if (!A_.allFinite() || !B_.allFinite() || !u0_.allFinite() || !std::isfinite(d_)) {
    throw InputError("rig plant: A, B, the base signal and the disturbance must be finite");
  }
}

RigState LinearRigPlant::derivative(const RigState& x, const EscCommand& u_us) const {
  const Eigen::Vector2d d2 = A_ * x.head<2>() + B_ * (u_us - u0_);
  return RigState(d2[0], d2[1] + d_, 0.0, 0.0);
}

RigState LinearRigPlant::rest_state(const EscCommand&) const { return RigState::Zero(); }

std::string LinearRigPlant::description() const {
  return "linear model x' = A x + B (u - u0) (thesis eq. 3.8)";
}

NonlinearRigPlant::NonlinearRigPlant(const models::Rig1DofParameters& rig,
                                     const models::RigPlantOptions& options)
    : rig_(rig), options_(options) {
  models::validate(rig_);
  if (options_.motor_lag && !(options_.motor_time_constant_s > 0.0 &&
                              std::isfinite(options_.motor_time_constant_s))) {
    throw InputError("rig plant: the motor time constant must be positive");
  }
  if (options_.friction && !(options_.viscous_friction_N_m_s_per_rad >= 0.0 &&
                             std::isfinite(options_.viscous_friction_N_m_s_per_rad))) {
    throw InputError("rig plant: the viscous friction must be non-negative");
  }
  if (!std::isfinite(options_.base_signal_us)) throw InputError("rig plant: base signal not finite");
}

RigState NonlinearRigPlant::derivative(const RigState& x, const EscCommand& u_us) const {
  return models::rig_dynamics(rig_, options_, x, u_us, 0.0);
}

RigState NonlinearRigPlant::rest_state(const EscCommand& u_us) const {
  return models::rig_rest_state(rig_, options_, u_us);
}

std::string NonlinearRigPlant::description() const {
  return fmt::format("nonlinear rig model (models/rig_1dof.h): affine thrust {}, motor lag {}{}, "
                     "friction {}",
                     options_.affine_thrust ? "on" : "off", options_.motor_lag ? "on" : "off",
                     options_.motor_lag ? fmt::format(" (tau = {} s)", options_.motor_time_constant_s)
                                        : std::string(),
                     options_.friction ? "on" : "off");
}

LinearRigPlant LinearRigPlant::thesis_as_published() {
  constexpr double kRadPerDeg = std::numbers::pi / 180.0;
  Eigen::Matrix2d A;
  A << 0.0, 1.0, 0.0, 0.0;
  Eigen::Matrix2d B;
  B << 0.0, 0.0, 61.78827 * kRadPerDeg, -71.70997 * kRadPerDeg;
  return LinearRigPlant(A, B, Eigen::Vector2d(1300.0, 1300.0), 0.0);
}

void advance(const RigPlant& plant, RigState& x, const EscCommand& u_us, double h,
             double max_step_s) {
  if (!(h > 0.0)) return;
  const int n = std::max(1, static_cast<int>(std::ceil(h / max_step_s - 1e-9)));
  const double dt = h / n;
  const auto f = [&](double, const RigState& s) { return plant.derivative(s, u_us); };
  for (int i = 0; i < n; ++i) sim::rk4_step(f, 0.0, dt, x);
}

namespace {
std::int16_t to_lsb(double v) {
  return static_cast<std::int16_t>(std::clamp(std::round(v), -32768.0, 32767.0));
}
}  // namespace

embedded::mpu6050::RawSample sensor_sample(const RigState& x) {
  constexpr double kLsbPerG = 16384.0;
  constexpr double kLsbPerDegS = 131.0;
  embedded::mpu6050::RawSample s{};
  s.accel[0] = to_lsb(-std::sin(x[0]) * kLsbPerG);
  s.accel[1] = 0;
  s.accel[2] = to_lsb(std::cos(x[0]) * kLsbPerG);
  s.gyro[0] = 0;
  s.gyro[1] = to_lsb(x[1] * (180.0 / std::numbers::pi) * kLsbPerDegS);
  return s;
}

std::array<std::uint8_t, 14> sensor_registers(const embedded::mpu6050::RawSample& s) {
  std::array<std::uint8_t, 14> r{};
  const auto put = [&](int at, std::int16_t v) {
    const auto u = static_cast<std::uint16_t>(v);
    r[at] = static_cast<std::uint8_t>(u >> 8);
    r[at + 1] = static_cast<std::uint8_t>(u & 0xFF);
  };
  put(0, s.accel[0]);
  put(2, s.accel[1]);
  put(4, s.accel[2]);
  put(6, 0);  // temperature
  put(8, s.gyro[0]);
  put(10, s.gyro[1]);
  put(12, 0);  // gyro z
  return r;
}

}  // namespace quadlab::firmware
