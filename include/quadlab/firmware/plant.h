// The rig as the firmware loop sees it: a plant driven by the two ESC pulse widths, and the
// MPU6050 readings it produces. Shared by the host software-in-the-loop simulation (sil.h) and
// the processor-in-the-loop harness (pil/), so that both close the loop through the same model.
//
// RigPlant is the minimal interface the loop needs; LinearRigPlant implements it for the
// state-space model of thesis 000 (eq. 3.8). The rig study's model (models/rig_1dof.h) plugs in
// behind the same interface.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "quadlab_embedded/mpu6050.h"

namespace quadlab::firmware {

/// x = [θ rad, ω rad/s], u = ESC pulse widths [µs] (motor 4, motor 2).
using RigState = Eigen::Vector2d;
using EscCommand = Eigen::Vector2d;

class RigPlant {
 public:
  virtual ~RigPlant() = default;
  /// ẋ = f(x, u) [rad/s, rad/s²].
  virtual RigState derivative(const RigState& x, const EscCommand& u_us) const = 0;
};

/// ẋ = A·x + B·(u − u0) + [0; d]: A [1/s…], B [rad/s² per µs in row 2], u0 the base signal [µs],
/// d a constant angular acceleration [rad/s²] (e.g. the two motors' thrust mismatch at u0).
class LinearRigPlant final : public RigPlant {
 public:
  LinearRigPlant(const Eigen::Matrix2d& A, const Eigen::Matrix2d& B_per_us,
                 const Eigen::Vector2d& u0_us, double disturbance_rad_s2 = 0.0);
  RigState derivative(const RigState& x, const EscCommand& u_us) const override;

  /// The thesis's model as published (SPEC.md): A = [0 1; 0 0], B = [0 0; 61.78827 −71.70997]
  /// read as °/s² per µs (converted here to rad/s² per µs), u0 = 1300 µs, d = 0.
  static LinearRigPlant thesis_as_published();

 private:
  Eigen::Matrix2d A_, B_;
  Eigen::Vector2d u0_;
  double d_;
};

/// Advances x by h ≥ 0 [s] with u held, by classical RK4 substeps of at most max_step_s.
void advance(const RigPlant& plant, RigState& x, const EscCommand& u_us, double h,
             double max_step_s = 5e-4);

/// The MPU6050 reading at state x (the sensor at the pivot, no noise): gravity in the sensor
/// frame a = g·[−sin θ, 0, cos θ] → 16384 LSB/g, gyro y = ω → 131 LSB/(°/s), each rounded to the
/// nearest count and clamped to int16.
embedded::mpu6050::RawSample sensor_sample(const RigState& x);

/// The sensor's register bytes 0x3B…0x48 for a reading (accel x,y,z, temperature 0, gyro x,y,z;
/// big-endian).
std::array<std::uint8_t, 14> sensor_registers(const embedded::mpu6050::RawSample& s);

}  // namespace quadlab::firmware
