#include "quadlab/firmware/plant.h"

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
  RigState dx = A_ * x + B_ * (u_us - u0_);
  dx[1] += d_;
  return dx;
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
