// The closed-loop workload of issue 8 and its fast simulator: the thesis-001 nonlinear quadrotor
// (eq. 2.33, small-angle kinematics, z down) under LQR with integral action on the hover
// linearization, following a helix, integrated by RK4 at 1 kHz.
//
// Loop state s (16): the 12 plant states (models::StateIndex order) then ξ (4 integrators) with
//   ξ̇ = [x − x_r(t), y − y_r(t), z − z_r(t), ψ]
// evaluated at each RK4 stage's time. The control is sampled once per step at t_k = k·dt from the
// state and the reference at t_k and held over the four stages (zero-order hold):
//   u_k = [m g, 0, 0, 0] − K·[s_k − s_ref(t_k)]
// where s_ref holds the helix position and velocity (x_r = sin 0.1t, y_r = cos 0.1t,
// z_r = −0.3t) and zeros elsewhere, and K (4×16) is the LQR gain of the augmented hover model
// (hover_lqi_augmented_model) with Q = I₁₆, R = I₄.
//
// HoverLqiSimulator is the fast engine: fixed-size types, no allocation, the helix's sin/cos once
// per step (the half- and full-step values by an exact angle-addition rotation). With small-angle
// kinematics (the workload's) the RK4 step is restructured so that its sines and cosines do not
// form a serial chain: the rotational subsystem (φ θ ψ p q r) needs no trigonometry and, with the
// input held, does not depend on position or velocity, so its four stages come first; the twelve
// sin/cos of the four stages' angles are then independent and evaluated as three 4-lane vectors
// (sincos_fast_lanes, sim/fast_math.h); the translational stages have a closed form. The state is
// held in 4-lane vectors, the gain product is taken column by column (the same cost for any K, so
// the block structure is not needed there), and the loop is compiled for the x86-64 baseline and
// for AVX2, chosen at run time (same bits). Other kinematics take the general stage-by-stage RK4
// (run_stagewise), which exploits the block structure of K (altitude, yaw and lateral channels
// decouple at hover) when K has it. The plain reference implementation both are tested against
// (to 1e-9) is sim/hover_lqi_reference.h.
#pragma once

#include <Eigen/Core>

#include "quadlab/core/types.h"
#include "quadlab/models/quadrotor_6dof.h"

namespace quadlab::sim {

/// Size of the loop state: the 12 vehicle states x y z vx vy vz φ θ ψ p q r, then 4 integrators ξ.
constexpr int kLoopStateSize = 16;
/// The loop state (order above; SI units, angles in rad).
using LoopState = Eigen::Matrix<double, kLoopStateSize, 1>;
/// The 4×16 LQI gain: inputs U1..U4 (thrust [N], moments L, M, N [N·m]) by loop state.
using LoopGain = Eigen::Matrix<double, 4, kLoopStateSize>;

/// Integrator entries of the loop state.
enum LoopIndex : int { kXiX = 12, kXiY, kXiZ, kXiPsi };

/// Everything that defines the issue-8 run.
struct HoverLqiWorkload {
  models::QuadrotorParams params;  ///< issue 8: m 1.03, Ixx = Iyy = 0.01683, Izz 0.02834, Jr 5e-5, Ω 250, g 9.81
  LoopGain K = LoopGain::Zero();   ///< u = ū − K (s − s_ref)
  double dt_s = 1e-3;              ///< RK4 step = control period [s]
  long steps = 20000;              ///< number of steps of run()
};

/// The augmented hover model of the workload: Ã = [A 0; C 0], B̃ = [B; 0] (16×16, 16×4), where
/// A, B are the exact hover Jacobians (models/linearize.h, gyroscopic terms included) and C
/// selects x, y, z, ψ (ξ̇ = C x; the reference enters as −r).
void hover_lqi_augmented_model(const models::QuadrotorParams& P, Matrix& A_aug, Matrix& B_aug);

/// The workload exactly as issue 8 states it, with K = lqr(Ã, B̃, I₁₆, I₄) from design/lqr.h.
/// Throws NumericalError if the LQR fails.
HoverLqiWorkload issue8_workload();

/// Fast fixed-step simulator of the workload (see the file comment).
class HoverLqiSimulator {
 public:
  /// Validates the parameters (InputError) and inspects K's structure. dt must be > 0.
  explicit HoverLqiSimulator(const HoverLqiWorkload& workload);

  /// Runs `steps` steps from s0 at step index `first_step` (t = first_step·dt) and returns the
  /// loop state after the last step. No allocation.
  LoopState run(const LoopState& s0, long first_step, long steps) const;
  /// Runs workload.steps steps from rest at the origin (s = 0, t = 0).
  LoopState run() const { return run(LoopState::Zero(), 0, workload_.steps); }
  /// The general path, what run() uses for full-Euler kinematics: stage-by-stage RK4 through
  /// models::quadrotor_derivative, the Euler angles' sin/cos (sincos_fast) once per stage. Same
  /// arguments and result as run() (equal to rounding); public as the benchmark baseline of the
  /// restructured small-angle step and for tests.
  LoopState run_stagewise(const LoopState& s0, long first_step, long steps) const;

  /// run() restricted to the x86-64 baseline instruction set (SSE2) even when the CPU has AVX2:
  /// the same bits as run() (no FMA on either path). For the test of that and for benchmarks.
  LoopState run_baseline_isa(const LoopState& s0, long first_step, long steps) const;
  /// The code path run() takes for the restructured step on this CPU: "avx2" or "sse2".
  static const char* isa();

  /// True when run() takes the restructured small-angle step (params.kinematics is kSmallAngle).
  bool uses_restructured_step() const {
    return workload_.params.kinematics == models::Kinematics::kSmallAngle;
  }

  /// True when K's off-block entries are all ≤ 1e-12·max|K|; run_stagewise then uses the
  /// block-sparse product (the restructured step's column-wise product costs the same for any K).
  bool uses_block_gain() const { return block_gain_; }
  const HoverLqiWorkload& workload() const { return workload_; }  ///< the workload it runs

 private:
  HoverLqiWorkload workload_;
  bool block_gain_ = false;
  Eigen::Matrix<double, 2, 10> K_lateral_;  // rows U2, U3 on x y vx vy φ θ p q ξx ξy
  Eigen::Vector3d K_alt_;                   // U1 on z vz ξz
  Eigen::Vector3d K_yaw_;                   // U4 on ψ r ξψ
};

}  // namespace quadlab::sim
