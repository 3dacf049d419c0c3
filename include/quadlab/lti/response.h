/// \file
/// Time responses of state-space systems: step, impulse, initial condition and lsim.
///
/// Continuous systems are simulated by exact discretization on the time grid (the input held
/// between samples by a zero- or first-order hold, as MATLAB's lsim), not by an ODE solver: with a
/// uniform step h, x[k+1] = e^{Ah} x[k] + Γ(u[k], u[k+1]) is exact for the held input. Nonuniform
/// grids are discretized once per distinct step. Discrete systems are simulated by their
/// recursion; their time grid must be t0 + k·Ts.
#pragma once

#include "quadlab/core/types.h"
#include "quadlab/lti/state_space.h"

namespace quadlab::lti {

/// A simulated response on N samples: t [s] (N), outputs y (ny × N), states x (nx × N).
struct TimeResponse {
  Vector t;  ///< sample times [s] (N)
  Matrix y;  ///< outputs, ny × N: column k is y(t[k])
  Matrix x;  ///< states, nx × N: column k is x(t[k])
};

/// How the input is interpolated between samples (continuous systems only).
enum class InputHold {
  kZoh,  ///< u(t) = u[k] on [t_k, t_{k+1})
  kFoh,  ///< u(t) linear between u[k] and u[k+1] (MATLAB lsim 'foh')
};

/// Options of lsim.
struct LsimOptions {
  /// Inter-sample behaviour of the input (continuous systems; discrete systems ignore it).
  InputHold hold = InputHold::kZoh;
  /// Initial state x(t0) (nx); empty means zero.
  Vector x0;
};

/// Response to the input samples `u` (nu × N, column k at time t[k]) on the strictly increasing
/// time grid `t` [s] (N ≥ 1), starting from `options.x0` at t[0]. y[k] = C x[k] + D u[k].
/// Discrete systems need t[k] = t[0] + k·Ts (to 1e-9·Ts).
/// Throws InputError on wrong sizes, non-finite entries, a time grid that is not strictly
/// increasing, or a discrete system whose grid is not its sample grid.
TimeResponse lsim(const StateSpace& sys, const Eigen::Ref<const Matrix>& u,
                  const Eigen::Ref<const Vector>& t, const LsimOptions& options = {});

/// As above, writing into `out` and reusing its storage when the sizes are unchanged: repeated
/// simulations of the same size (parameter sweeps, benchmarks) allocate nothing.
void lsim(const StateSpace& sys, const Eigen::Ref<const Matrix>& u,
          const Eigen::Ref<const Vector>& t, const LsimOptions& options, TimeResponse& out);

/// Time grid of a response. Zeros mean "choose automatically".
struct TimeGridOptions {
  /// Final time [s]. Automatic: long enough for the slowest stable mode to decay
  /// (≈ 8/|Re p| for the slowest, bounded to [1e-3, 1e4] s; 10 s if nothing decays).
  double t_final_s = 0.0;
  /// Step [s]. Continuous automatic: t_final/2000, refined to ≤ 0.1·2π/|p|max for the fastest
  /// pole (bounded to at most 1e6 samples). Discrete systems always use Ts (a different dt is an
  /// InputError).
  double dt_s = 0.0;
};

/// The uniform grid 0, dt, …, ≥ t_final chosen for `sys` (see TimeGridOptions).
/// Throws InputError on negative or non-finite options or more than 1e7 samples.
Vector time_grid(const StateSpace& sys, const TimeGridOptions& options = {});

/// Unit-step response from rest for input `input` (0-based), on `time_grid(sys, grid)`.
/// Throws InputError if `input` is out of range.
TimeResponse step(const StateSpace& sys, Eigen::Index input = 0, const TimeGridOptions& grid = {});
/// Unit-step response on a given grid t (the step is applied at t[0]).
TimeResponse step(const StateSpace& sys, Eigen::Index input, const Eigen::Ref<const Vector>& t);

/// Impulse response for input `input` (0-based). Continuous: y(t) = C e^{At} B_j (a direct
/// feedthrough's Dirac at t = 0 is not representable and is omitted, as MATLAB/Octave do).
/// Discrete: the response to the unit pulse u[0] = 1 (Octave's convention).
TimeResponse impulse(const StateSpace& sys, Eigen::Index input = 0,
                     const TimeGridOptions& grid = {});

/// Free response from the initial state x0 (nx) with zero input.
TimeResponse initial(const StateSpace& sys, const Eigen::Ref<const Vector>& x0,
                     const TimeGridOptions& grid = {});

}  // namespace quadlab::lti
