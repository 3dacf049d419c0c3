/// \file
/// The 1-DOF quadrotor rig of thesis 000: a bar on a pivot at its centre of mass, motor 4 and
/// motor 2 at distance l on either side, roll angle φ measured by an MPU6050.
///
/// ~~~
///   Jx·φ̈ = l·(F4 − F2) − c·φ̇ + τ_d           (eq. 2.22 + 2.35, plus pivot friction c, disturbance τ_d)
///   Fi = kᵢ·δᵢ + aᵢ                           (affine thrust curve, section 4.1, δ in µs of PWM)
/// ~~~
///
/// Linearized with thrust deviations Fi − Fi(base) = kᵢ·(δᵢ − base) this is eq. 3.8:
/// ~~~
///   ẋ = [0 1; 0 0]x + [0 0; l·k′/Jx, −l·k″/Jx]·[δ4; δ2],  y = [1 0]x.
/// ~~~
///
/// Units (the heart of SPEC.md's note on the thesis): the thesis's thrust tables are mN labelled
/// N, so its k′ = 4.0266 is mN/µs and its B = 61.79 is, physically, mN·m/(kg·m²) per µs =
/// 1e-3 rad/s² per µs. The thesis then reads its states as degrees. The variants below make each
/// reading explicit:
/// ~~~
///   kAsPublished      B = l·k[mN/µs]/Jx, states [deg, deg/s]  → 61.78827, −71.70997
///   kPhysical         B = l·k[N/µs]/Jx,  states [rad, rad/s]  → 0.06178827, −0.07170997
///   kPhysicalDegrees  the physical plant with states in [deg, deg/s] (what the firmware's law,
///                     which works in degrees, actually faces): B = (180/π)·l·k[N/µs]/Jx
///                     → 3.540207, −4.108680, i.e. 17.453 times smaller than as published
///   kAppendixA        Appendix A's script, B = [0 0; 1·K1/Jx, −1·K2/Jx] (l dropped; k in mN/µs):
///                     294.23, −341.48 — does not reproduce the thesis (shown for the record)
/// ~~~
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>

#include "quadlab/lti/state_space.h"

namespace quadlab::models {

/// Affine thrust curve F = slope·δ + intercept, δ the PWM pulse width [µs].
struct ThrustLine {
  double slope_N_per_us = 0.0;  ///< k, thrust per µs of pulse width [N/µs] (> 0)
  double intercept_N = 0.0;     ///< a, the line's value at δ = 0 [N] (an extrapolation)
  /// F [N] at pulse width `signal_us` [µs]; not clipped (a negative value is possible).
  double thrust_N(double signal_us) const { return slope_N_per_us * signal_us + intercept_N; }
};

/// The rig's physical parameters, SI units (checked by validate()).
struct Rig1DofParameters {
  double inertia_kg_m2 = 0.0;  ///< Jx about the pivot [kg·m²]
  double arm_length_m = 0.0;   ///< l, pivot to each motor axis [m]
  ThrustLine motor4;           ///< raises φ (positive torque)
  ThrustLine motor2;           ///< lowers φ
};

/// Throws InputError naming the field if Jx or l is not positive and finite, or a slope is not
/// positive.
void validate(const Rig1DofParameters& p);

/// Which reading of the thesis's units rig_linear_model builds (the table in the file comment):
/// kAsPublished (k in mN/µs, states in degrees: the thesis's B), kPhysical (SI, radians),
/// kPhysicalDegrees (SI plant, states in degrees, what the firmware's law faces), kAppendixA
/// (Appendix A's script, arm length dropped).
enum class Rig1DofVariant { kAsPublished, kPhysical, kPhysicalDegrees, kAppendixA };

/// "as_published", "physical", "physical_deg", "appendix_a".
const char* to_string(Rig1DofVariant v);

/// Eq. 3.8 in the chosen variant (see the header comment): states [φ, φ̇], inputs [δ4, δ2] as
/// deviations from the base signal [µs], output φ. Continuous. Throws as validate().
lti::StateSpace rig_linear_model(const Rig1DofParameters& p, Rig1DofVariant v);

/// The constant torque [N·m] the two affine curves produce at a common signal (l·(F4 − F2));
/// non-zero when the intercepts do not balance (thesis: −0.02524 N·m at 1300 µs).
double imbalance_torque_N_m(const Rig1DofParameters& p, double signal_us);

// ---------------------------------------------------------------------------------------------
// The rig as it runs (nonlinear, sampled elsewhere: sim/rig_sampled_loop.h)

/// Physical effects of the plant, each switchable.
struct RigPlantOptions {
  /// true: Fi = kᵢδᵢ + aᵢ (the fitted affine curves; their imbalance at the base signal is a
  /// constant torque) and thrust is clipped at 0 (a propeller does not pull). false: thrust
  /// deviations only, Fi = kᵢ(δᵢ − base) — the linear model's assumption.
  bool affine_thrust = true;
  /// The operating pulse width both motors sit at [µs]; the deviation model (affine_thrust
  /// false) and the linear model measure δ from it.
  double base_signal_us = 1300.0;
  /// First-order lag of each motor's thrust towards its commanded value, τ·Ḟ = F_cmd − F.
  bool motor_lag = true;
  /// τ of the motor lag [s] (> 0; used only with motor_lag).
  double motor_time_constant_s = 0.05;
  /// Viscous friction at the pivot, c [N·m·s/rad].
  bool friction = true;
  /// c [N·m·s/rad] (≥ 0; used only with friction).
  double viscous_friction_N_m_s_per_rad = 0.002;
};

/// Continuous state of the rig: φ [rad], φ̇ [rad/s], F4 [N], F2 [N] (thrust states; with the
/// motor lag off they are not integrated and stay at their initial value).
using RigState = Eigen::Vector4d;

/// Thrust [N] commanded by signal `signal_us` on a motor (curve or deviation, see options).
double rig_commanded_thrust_N(const ThrustLine& m, const RigPlantOptions& o, double signal_us);

/// ẋ of the rig for the PWM signals `pwm_us` = [δ4, δ2] held constant and an external torque
/// `disturbance_N_m` (manual pushes, thesis Figure 17).
RigState rig_dynamics(const Rig1DofParameters& p, const RigPlantOptions& o, const RigState& x,
                      const Eigen::Vector2d& pwm_us, double disturbance_N_m);

/// The constants of rig_dynamics, computed once (reciprocals hoisted out of the inner loop).
struct RigDynamicsCoefficients {
  double arm_over_inertia = 0.0;       ///< l/Jx [1/(kg·m)]
  double friction_over_inertia = 0.0;  ///< c/Jx [1/s] (0 with friction off)
  double inv_inertia = 0.0;            ///< 1/Jx
  double inv_motor_tau = 0.0;          ///< 1/τ [1/s] (0 with the lag off)
  bool motor_lag = false;              ///< RigPlantOptions::motor_lag: thrusts are states
};
/// The coefficients of rig_dynamics for `p` and `o`. Does not validate: call validate(p) first
/// (a zero Jx or τ would give infinite coefficients).
RigDynamicsCoefficients rig_coefficients(const Rig1DofParameters& p, const RigPlantOptions& o);

/// ẋ for given commanded thrusts [N] (what rig_dynamics computes from the signals first); inline
/// for the simulator's inner loop, where the signals — and so the commanded thrusts — are held
/// over a whole control period.
inline RigState rig_dynamics_from_thrust(const RigDynamicsCoefficients& k, const RigState& x,
                                         double thrust4_cmd_N, double thrust2_cmd_N,
                                         double disturbance_N_m) {
  RigState dx;
  double f4 = thrust4_cmd_N, f2 = thrust2_cmd_N;
  if (k.motor_lag) {
    f4 = x(2);
    f2 = x(3);
    dx(2) = (thrust4_cmd_N - x(2)) * k.inv_motor_tau;
    dx(3) = (thrust2_cmd_N - x(3)) * k.inv_motor_tau;
  } else {
    dx(2) = 0.0;
    dx(3) = 0.0;
  }
  dx(0) = x(1);
  dx(1) = k.arm_over_inertia * (f4 - f2) - k.friction_over_inertia * x(1) +
          k.inv_inertia * disturbance_N_m;
  return dx;
}

/// The state at rest at φ = 0 with the motors at `pwm_us` (thrust states at their steady
/// values).
RigState rig_rest_state(const Rig1DofParameters& p, const RigPlantOptions& o,
                        const Eigen::Vector2d& pwm_us);

// ---------------------------------------------------------------------------------------------
// MPU6050 and the firmware's attitude estimate (Appendix B, `angulo()`)

/// The sensor and filter model of Mpu6050 (noise, bias, quantization, filter weight, seed).
struct Mpu6050Options {
  /// false: ideal sensing, the law sees the true angle [deg] and rate [deg/s].
  bool enabled = true;
  double accel_noise_g = 0.02;      ///< white noise on each accelerometer axis [g] (motor vibration)
  double accel_bias_g = 0.0;        ///< bias on the x axis (the one that measures the tilt) [g]
  double gyro_noise_deg_s = 0.1;    ///< white noise on the gyro [deg/s]
  double gyro_bias_deg_s = 0.0;     ///< the firmware does not calibrate the gyro offset [deg/s]
  /// Round to the sensor's LSB: 16384 LSB/g (±2 g), 131 LSB/(deg/s) (±250 deg/s); int16 clipped.
  bool quantize = true;
  double gyro_weight = 0.98;        ///< complementary filter: a = w(a + ω·dt) + (1 − w)·acc_angle
  unsigned seed = 1;                ///< noise generator seed (std::mt19937)
};

/// What the firmware's control law reads: Total_angle[1] [deg] and Gyro_angle[1] [deg/s].
struct RigMeasurement {
  double angle_deg = 0.0;   ///< filtered roll angle estimate [deg] (Total_angle[1])
  double rate_deg_s = 0.0;  ///< gyro roll rate, with bias, noise and quantization [deg/s] (Gyro_angle[1])
};

/// The MPU6050 plus the complementary filter, stepped once per control period.
class Mpu6050 {
 public:
  /// A sensor with options `o` (not validated), filter at angle 0, noise seeded with o.seed.
  explicit Mpu6050(const Mpu6050Options& o);
  /// Restarts the filter at angle 0 (the firmware's initial Total_angle) and the noise sequence.
  void reset();
  /// Reads the sensor at true angle `angle_rad`, rate `rate_rad_s` and runs one filter update
  /// with elapsed time `dt_s`. The accelerometer sees gravity only (the sensor sits on the pivot
  /// axis): a = (−sin φ, 0, cos φ) g; the firmware's acc_angle = atan(−ax/√(ay² + az²)).
  RigMeasurement read(double angle_rad, double rate_rad_s, double dt_s);
  const Mpu6050Options& options() const { return o_; }  ///< the options given at construction

 private:
  Mpu6050Options o_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double angle_deg_ = 0.0;
};

}  // namespace quadlab::models
