// Batch mode of the issue-8 closed loop (sim/hover_lqi_loop.h): many trajectories of the same
// controller at once, each with its own vehicle parameters, actuator errors, motor lag and initial
// state, vectorised across trajectories (structure of arrays, one SIMD lane per trajectory).
//
// Per trajectory i the loop is the issue-8 loop with three actuator additions:
//   command     u_k = ū − K·[s_k − s_ref(t_k)],  ū = [hover_thrust_N, 0, 0, 0]   (controller)
//   motor lag   ȧ = (u_k − a)/τ_i over the step (exact solution, a(t_k + c·h) = u_k + (a_k − u_k)·e^(−c·h/τ));
//               τ_i = 0: no lag, a = u_k over the step
//   applied     U = g_i ⊙ a + o_i   (per-channel gain and offset: thrust-slope, arm-length and
//               thrust-offset errors; g = 1, o = 0 is the ideal actuator)
//   plant       eq. 2.33, small-angle kinematics, with trajectory i's mass, g, inertias, Jr, Ω.
// K, ū, the reference and dt are shared by the batch (one controller, many plants): this is the
// robustness study of issue 8 "Monte Carlo".
//
// Results are deterministic and independent of how trajectories are grouped: every trajectory is
// computed with the same IEEE operations in its own lane (no FMA contraction, no cross-lane
// arithmetic), so a trajectory's result does not depend on its position in the batch, on the
// batch size, on the SIMD width the CPU offers (SSE2, AVX2 or AVX-512 code is chosen at run time)
// or on the thread that runs it. With an ideal actuator (g = 1, o = 0, τ = 0), the workload's
// vehicle and the workload's ū and reference, trajectory i equals detail::hover_lqi_run_single
// (the same kernel in scalar code) bit for bit, and HoverLqiSimulator::run (its own restructured
// step, sums associated differently) to rounding: 2e-11 after 3,000 steps, 1e-10 tested
// (sim/hover_lqi_batch_test.cc); both equal the plain reference to 1e-9.
//
// Kernel: for small-angle kinematics with the input held over the step the rotational subsystem
// does not depend on position or velocity, so the translational RK4 stages have a closed form
// (x' = x + h v + h²/6 (a₁ + a₂ + a₃), v' = v + h/6 (a₁ + 2a₂ + 2a₃ + a₄)); the same RK4 step,
// re-associated (src/sim/hover_lqi_batch.cc).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "quadlab/models/quadrotor_6dof.h"
#include "quadlab/sim/hover_lqi_loop.h"

namespace quadlab::sim {

/// The reference the batch follows (shared by all trajectories): a helix about a vertical axis
///   x_r = x0 + a·sin(ω t),  y_r = y0 + a·cos(ω t),  z_r = z0 + v_z·t,  ψ_r = ψ0,
/// with velocities ẋ_r = a ω cos(ω t), ẏ_r = −a ω sin(ω t), ż_r = v_z, all other reference
/// states zero. The defaults are issue 8's helix; a = 0, v_z = 0 gives a set-point (step) from
/// the initial state to (x0, y0, z0, ψ0).
struct HelixReference {
  double radius_m = 1.0;            ///< a [m]
  double rate_rad_s = 0.1;          ///< ω [rad/s]
  double climb_rate_m_s = -0.3;     ///< v_z [m/s] (z down: negative climbs)
  double x0_m = 0.0;                ///< x0 [m]
  double y0_m = 0.0;                ///< y0 [m]
  double z0_m = 0.0;                ///< z0 [m]
  double yaw_rad = 0.0;             ///< ψ0 [rad]
};

/// The controller and time grid shared by every trajectory of a batch.
struct HoverLqiController {
  LoopGain K = LoopGain::Zero();    ///< 4×16 gain on [s − s_ref; ξ] (u = ū − K·e)
  double hover_thrust_N = 1.03 * 9.81;  ///< ū₁, the controller's feed-forward thrust (its nominal m·g) [N]
  HelixReference reference;         ///< the reference followed (default: issue 8's helix)
  double dt_s = 1e-3;               ///< RK4 step = control period [s]

  /// The issue-8 controller: workload.K, ū₁ = m·g of workload.params, the issue-8 helix, workload.dt_s.
  static HoverLqiController from_workload(const HoverLqiWorkload& workload);
};

/// One trajectory of a batch: the plant it flies, its actuator and where it starts.
struct HoverLqiTrajectory {
  /// The true vehicle: mass_kg, gravity_m_s2, Ixx/Iyy/Izz_kg_m2, rotor_inertia_kg_m2 and
  /// gyro_rotor_speed_rad_s are used; kinematics must be Kinematics::kSmallAngle (the batch
  /// kernel relies on it); arm_length_m, thrust_coeff and moment_coeff are not used by this
  /// force/moment-input model (model their errors through input_gain).
  models::QuadrotorParams vehicle;
  /// Per-channel actuator gain g (applied U = g ⊙ a + o); e.g. a thrust-slope error of +5 % is
  /// g = [1.05, 1.05, 1.05, 1.05]·, an arm 2 % long is g₂ = g₃ = 1.02. Must be finite.
  models::Input6 input_gain = models::Input6::Ones();
  /// Per-channel actuator offset o [N, N·m, N·m, N·m]. Must be finite.
  models::Input6 input_offset = models::Input6::Zero();
  /// First-order motor lag τ [s] on all four channels (0 = none). Must be ≥ 0 and finite. The
  /// lag's output starts at the first step's command (the vehicle was trimmed before t0).
  double motor_time_constant_s = 0.0;
  /// Loop state at the first step (12 plant states, models::StateIndex order, then ξ).
  LoopState initial_state = LoopState::Zero();
};

/// What a batch run returns.
struct HoverLqiBatchResult {
  /// Loop state of each trajectory after the last step (same order as the input trajectories).
  std::vector<LoopState> final_state;
  /// Number of recorded samples per trajectory: 1 + steps / record_every (the initial state is
  /// sample 0), or 0 when recording is off.
  long samples_per_trajectory = 0;
  /// Recorded states, trajectory-major: samples[i·samples_per_trajectory + j] is trajectory i
  /// after j·record_every steps. Empty when recording is off.
  std::vector<LoopState> samples;
  /// True where every state of the trajectory stayed finite (NaN/Inf means it diverged).
  std::vector<bool> finite;
};

/// Options of one batch run.
struct HoverLqiBatchOptions {
  long steps = 20000;        ///< RK4 steps per trajectory (≥ 0)
  long first_step = 0;       ///< index k of the first step: t = (first_step + j)·dt (≥ 0)
  long record_every = 0;     ///< record the state every this many steps (0 = only the final state)
};

/// Batch engine: validates the controller once, then runs any number of trajectories.
class HoverLqiBatchSimulator {
 public:
  /// Checks the controller: K finite, dt > 0 and finite, ū₁ and the reference finite; throws
  /// InputError naming the field otherwise. Detects K's block structure as HoverLqiSimulator does.
  explicit HoverLqiBatchSimulator(const HoverLqiController& controller);

  /// Runs every trajectory for options.steps steps and returns their final (and recorded) states.
  /// Throws InputError naming the trajectory index and field for an invalid trajectory
  /// (vehicle.validate(), full-Euler kinematics, non-finite gain/offset, negative τ, non-finite
  /// initial state) or invalid options, before any simulation. Allocates only the result.
  HoverLqiBatchResult run(std::span<const HoverLqiTrajectory> trajectories,
                          const HoverLqiBatchOptions& options) const;

  /// Same as run() but reuses `out`'s storage (no allocation when its sizes already fit).
  void run(std::span<const HoverLqiTrajectory> trajectories, const HoverLqiBatchOptions& options,
           HoverLqiBatchResult& out) const;

  /// True when K's off-block entries are negligible and the block-sparse product is used.
  bool uses_block_gain() const { return block_gain_; }
  /// The controller given at construction.
  const HoverLqiController& controller() const { return controller_; }
  /// Trajectories computed together in one SIMD block by the code path chosen for this CPU
  /// (2 with SSE2, 4 with AVX2, 8 with AVX-512); a performance detail, results do not depend on it.
  static int lanes();
  /// Name of the code path chosen for this CPU: "avx512", "avx2" or "sse2".
  static const char* isa();

 private:
  HoverLqiController controller_;
  bool block_gain_ = false;
};

/// The issue-8 trajectory: the workload's vehicle, ideal actuator, rest at the origin.
HoverLqiTrajectory issue8_trajectory(const HoverLqiWorkload& workload);

namespace detail {
/// The batch kernel for one trajectory in scalar code (ideal actuator): equals a batch lane bit for
/// bit; used by the tests and the bench command to check the batch. Runs `steps` steps of the loop
/// from s0 at step index first_step. block_gain must be has_block_structure(controller.K) or false.
LoopState hover_lqi_run_single(const HoverLqiController& controller, bool block_gain,
                               const models::QuadrotorParams& vehicle, const LoopState& s0,
                               long first_step, long steps);
/// Limits the batch's code path to at most `level` (0 SSE2, 1 AVX2, 2 AVX-512, clamped to 0..2;
/// the default is 2, i.e. the best the CPU has) and returns the level now in effect on this CPU.
/// For tests and benchmarks comparing the paths; process-wide, not meant to be changed while a
/// batch runs.
int set_batch_isa_limit(int level);
/// True when K has the hover block structure (altitude: U1 on z, vz, ξz; yaw: U4 on ψ, r, ξψ;
/// lateral: U2, U3 on x, y, vx, vy, φ, θ, p, q, ξx, ξy), every other entry ≤ 1e-12·max|K|.
bool has_block_structure(const LoopGain& K);
}  // namespace detail

}  // namespace quadlab::sim
