// The rig as the firmware loop sees it: a plant driven by the two ESC pulse widths, and the
// MPU6050 readings it produces. Shared by the host software-in-the-loop simulation (sil.h) and
// the processor-in-the-loop harness (pil/), so that both close the loop through the same model.
//
// RigPlant is the minimal interface the loop needs. NonlinearRigPlant is the rig study's model
// (models/rig_1dof.h: affine thrust curves clipped at zero, first-order motor lag, pivot
// friction — each as the study configures it); LinearRigPlant is the state-space model of
// thesis 000 (eq. 3.8), kept for plain design files and as an option.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "quadlab/models/rig_1dof.h"
#include "quadlab_embedded/mpu6050.h"

namespace quadlab::firmware {

/// x = [θ rad, ω rad/s, F4 N, F2 N] (the thrust states are used by plants with a motor lag; the
/// linear plant leaves them at zero) — the same layout as models::RigState.
using RigState = Eigen::Vector4d;
/// u = ESC pulse widths [µs] (motor 4, motor 2).
using EscCommand = Eigen::Vector2d;

/// A rig plant driven by the two ESC pulse widths.
class RigPlant {
 public:
  virtual ~RigPlant() = default;
  /// ẋ = f(x, u) [rad/s, rad/s², N/s, N/s].
  virtual RigState derivative(const RigState& x, const EscCommand& u_us) const = 0;
  /// The state at rest at θ = 0 with the ESCs at `u_us` (thrust states settled); where the loop
  /// releases the rig.
  virtual RigState rest_state(const EscCommand& u_us) const = 0;
  /// One line for reports: which model this is.
  virtual std::string description() const = 0;
};

/// The rig study's nonlinear rig (models::rig_dynamics) with no external torque.
class NonlinearRigPlant final : public RigPlant {
 public:
  /// Throws InputError as models::validate, or if an enabled motor time constant or friction
  /// coefficient is not positive/non-negative and finite.
  NonlinearRigPlant(const models::Rig1DofParameters& rig, const models::RigPlantOptions& options);
  RigState derivative(const RigState& x, const EscCommand& u_us) const override;
  RigState rest_state(const EscCommand& u_us) const override;
  std::string description() const override;

 private:
  models::Rig1DofParameters rig_;
  models::RigPlantOptions options_;
};

/// ẋ = A·x + B·(u − u0) + [0; d]: A [1/s…], B [rad/s² per µs in row 2], u0 the base signal [µs],
/// d a constant angular acceleration [rad/s²] (e.g. the two motors' thrust mismatch at u0).
class LinearRigPlant final : public RigPlant {
 public:
  /// Throws InputError if a number is not finite.
  LinearRigPlant(const Eigen::Matrix2d& A, const Eigen::Matrix2d& B_per_us,
                 const Eigen::Vector2d& u0_us, double disturbance_rad_s2 = 0.0);
  /// [A·x + B·(u − u0) + [0; d]; 0; 0].
  RigState derivative(const RigState& x, const EscCommand& u_us) const override;
  /// Zero.
  RigState rest_state(const EscCommand& u_us) const override;
  std::string description() const override;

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
