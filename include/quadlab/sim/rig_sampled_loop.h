// Sampled-data simulation of the 1-DOF rig as its firmware runs it (owned by the rig-1dof study;
// files sim/rig_* belong to it).
//
// Each control period Ts (10 ms in the firmware's loop()):
//   1. read the MPU6050 and update the complementary filter (models::Mpu6050),
//   2. the control law computes the PWM signals [δ4, δ2] from r, angle and rate (firmware units:
//      deg, deg/s, µs),
//   3. saturation to [min, max] µs and quantization to whole µs (Servo::write(int) truncates the
//      firmware's float), 4. optionally one period of computation delay,
//   5. the signals are held (ZOH) while the continuous plant is integrated with fixed-step RK4
//      (plant_step_s, an integer fraction of Ts) — models::rig_dynamics.
// The trace is recorded at the controller samples, like the firmware's serial log.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "quadlab/core/types.h"
#include "quadlab/models/rig_1dof.h"

namespace quadlab::sim {

// ---------------------------------------------------------------------------------------------
// Control laws (firmware units: angle deg, rate deg/s, signals µs)

/// A control law of the rig, called once per control period with the sensor reading.
class RigLaw {
 public:
  virtual ~RigLaw() = default;
  /// Clears internal state (integrators, previous errors).
  virtual void reset() = 0;
  /// PWM signals [δ4, δ2] in µs before saturation, for reference `r_deg` and measurement `m`;
  /// `dt_s` is the time since the previous call (the control period).
  virtual Eigen::Vector2d update(double r_deg, const models::RigMeasurement& m, double dt_s) = 0;
};

/// δ = base − K·[angle; rate] + k_r·r (thesis eq. 4.8, type-1 servo: k_r = K(:, 0)).
/// K is 2×2 [µs/deg, µs/(deg/s)], k_r 2 [µs/deg].
class StateFeedbackLaw final : public RigLaw {
 public:
  /// Law with gain K, reference gain k_r and base signal `base_us` [µs].
  StateFeedbackLaw(const Eigen::Matrix2d& K, const Eigen::Vector2d& k_r, double base_us);
  void reset() override {}
  Eigen::Vector2d update(double r_deg, const models::RigMeasurement& m, double dt_s) override;
  const Eigen::Matrix2d& K() const { return K_; }      ///< state gain [µs/deg, µs/(deg/s)]
  const Eigen::Vector2d& k_r() const { return k_r_; }  ///< reference gain [µs/deg]

 private:
  Eigen::Matrix2d K_;
  Eigen::Vector2d k_r_;
  double base_us_;
};

/// LQI in discrete time: z[k+1] = z[k] + Ts·(r − angle) (forward Euler),
/// δ = base − K·[angle; rate] − K_i·z + k_r·r. K 2×2, K_i 2 [µs/(deg·s)], k_r 2 (may be 0).
/// Anti-windup by conditional integration when `limits_us` = [min, max] is given (min < max):
/// z is frozen while a channel's command is outside the limits.
class IntegralStateFeedbackLaw final : public RigLaw {
 public:
  /// Law with gains K, K_i, k_r, base signal `base_us` [µs] and anti-windup `limits_us` (see above).
  IntegralStateFeedbackLaw(const Eigen::Matrix2d& K, const Eigen::Vector2d& K_i,
                           const Eigen::Vector2d& k_r, double base_us,
                           Eigen::Vector2d limits_us = Eigen::Vector2d(0.0, 0.0));
  void reset() override { z_ = 0.0; }
  Eigen::Vector2d update(double r_deg, const models::RigMeasurement& m, double dt_s) override;

 private:
  Eigen::Matrix2d K_;
  Eigen::Vector2d K_i_, k_r_;
  double base_us_;
  Eigen::Vector2d limits_us_;
  double z_ = 0.0;
};

/// The firmware's commented-out PID (Appendix B, controlador_PID): e = angle − r,
/// i += ki·e, d = kd·(e − e_prev)/dt, u = kp·e + i + d, δ4 = base − u, δ2 = base + u.
/// (The firmware wrote PWM_E/PWM_D around PWM = 1000 with limits [1200, 2000]; here the same
/// base and saturation as the state-space law are used so the laws compare on one rig.)
class PidLaw final : public RigLaw {
 public:
  /// PID with gains kp [µs/deg], ki [µs/deg per sample], kd [µs·s/deg] around `base_us` [µs].
  PidLaw(double kp, double ki, double kd, double base_us);
  void reset() override {
    integral_ = 0.0;
    previous_error_ = 0.0;
  }
  Eigen::Vector2d update(double r_deg, const models::RigMeasurement& m, double dt_s) override;

 private:
  double kp_, ki_, kd_, base_us_;
  double integral_ = 0.0, previous_error_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// References and disturbances

/// A piecewise-constant reference [deg]: value `values[i]` for t in (times[i], times[i+1]]
/// (the firmware's sinal() uses "<" on the left and "<=" on the right), `values[0]` before
/// times[1]... Built by the helpers below.
struct RigReference {
  std::vector<double> switch_times_s;  ///< increasing; the value changes just after each
  std::vector<double> values_deg;      ///< one more than switch_times_s
  /// One-sample pulse (the script's r_imp2(201) = 25): value `pulse_deg` on the single control
  /// sample k with t_k ≥ pulse_time_s first; NaN: no pulse.
  double pulse_time_s = std::numeric_limits<double>::quiet_NaN();
  double pulse_deg = 0.0;  ///< value of the one-sample pulse [deg]
  /// The reference at time `t_s` [s] (without the pulse, which the loop applies per sample).
  double at(double t_s) const;
};

/// A step of `amplitude_deg` at `time_s`.
RigReference step_reference(double amplitude_deg, double time_s);
/// The firmware's 60 s schedule (Appendix B, sinal()): 0° to 7 s, 25° to 15 s, 0° to 25 s, 25° to
/// 30 s, 0° to 40 s, 25° to 45 s, 0° to 55 s, 25° to 60 s (`amplitude_deg` instead of 25).
RigReference firmware_schedule(double amplitude_deg = 25.0);
/// A single-sample pulse of `amplitude_deg` at `time_s` (zero otherwise).
RigReference impulse_reference(double amplitude_deg, double time_s);

/// A rectangular external torque pulse (a manual push, thesis Figure 17).
struct TorquePulse {
  double start_s = 0.0;     ///< start time [s]
  double duration_s = 0.0;  ///< duration [s]
  double torque_N_m = 0.0;  ///< torque about the rig axis [N·m], positive as φ
};

// ---------------------------------------------------------------------------------------------
// The loop

/// Settings of simulate_rig(): sample times, duration, actuator limits and effects, disturbances.
struct RigLoopOptions {
  double control_period_s = 0.01;  ///< Ts of the law (firmware: 10 ms)
  double plant_step_s = 0.001;     ///< RK4 step; Ts/plant_step_s must be a whole number
  double duration_s = 2.0;         ///< simulated time [s]
  bool saturation = true;          ///< clamp the signals to [pwm_min_us, pwm_max_us]
  double pwm_min_us = 1200.0;      ///< lowest signal [µs]
  double pwm_max_us = 1400.0;      ///< highest signal [µs]
  bool pwm_quantization = true;    ///< truncate to whole µs
  bool computation_delay = false;  ///< apply the command one control period late
  double base_signal_us = 1300.0;  ///< signals held before the first command
  std::vector<TorquePulse> disturbances;  ///< external torque pulses
  double initial_angle_deg = 0.0;  ///< φ at t = 0 [deg], at rest
};

/// The simulated log, one row per control sample k (t = k·Ts).
struct RigTrace {
  Vector t_s;                 ///< sample times t_k [s]
  Vector reference_deg;       ///< reference r at t_k [deg]
  Vector angle_deg;           ///< true φ
  Vector rate_deg_s;          ///< true φ̇
  Vector measured_angle_deg;  ///< what the law read (Total_angle[1])
  Vector measured_rate_deg_s; ///< Gyro_angle[1]
  Vector pwm4_us;             ///< signal applied to motor 4 during [t_k, t_k+1) [µs]
  Vector pwm2_us;             ///< signal applied to motor 2 during [t_k, t_k+1) [µs]
  Vector command4_us;         ///< law output for motor 4 before saturation/quantization [µs]
  Vector command2_us;         ///< law output for motor 2 before saturation/quantization [µs]
};

/// Runs the loop. The plant starts at rest at `initial_angle_deg` with the motors at the base
/// signal (thrust states settled). Throws InputError if Ts ≤ 0, the plant step does not divide Ts,
/// the duration is not positive, or the limits are inverted.
RigTrace simulate_rig(const models::Rig1DofParameters& p, const models::RigPlantOptions& plant,
                      const models::Mpu6050Options& imu, RigLaw& law, const RigReference& r,
                      const RigLoopOptions& loop);

/// The same loop writing into `trace`: its columns are resized only when their length differs
/// from the run's, so repeated runs of one duration (Monte Carlo, parameter searches, the
/// benchmark) allocate nothing and touch no fresh memory pages. Same results, bit for bit, as the
/// returning overload; same exceptions (thrown before `trace` is modified).
void simulate_rig(const models::Rig1DofParameters& p, const models::RigPlantOptions& plant,
                  const models::Mpu6050Options& imu, RigLaw& law, const RigReference& r,
                  const RigLoopOptions& loop, RigTrace& trace);

}  // namespace quadlab::sim
