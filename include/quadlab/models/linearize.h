/// \file
/// Linearization of the 6-DOF quadrotor (models/quadrotor_6dof.h) at a trim point, by forward-mode
/// automatic differentiation (Eigen's AutoDiffScalar over the 16 = 12 states + 4 inputs): the
/// Jacobians are exact to rounding, with no step size to choose.
///
/// At hover (x̄ = 0 apart from the position, Ū = [m g 0 0 0], eq. 3.9–3.10) the
/// result is eq. 3.16: ẋ = vx, …, v̇x = −g θ, v̇y = g φ, v̇z = −U1/m, φ̇ = p, …,
/// ṗ = (−Jr Ω q + U2)/Ixx, q̇ = (Jr Ω p + U3)/Iyy, ṙ = U4/Izz.
#pragma once

#include <string>
#include <vector>

#include "quadlab/core/types.h"
#include "quadlab/lti/state_space.h"
#include "quadlab/models/quadrotor_6dof.h"

namespace quadlab::models {

/// An operating point: state and input.
struct TrimPoint {
  State6 x = State6::Zero();  ///< x̄, the 12 states in StateIndex order [m, m/s, rad, rad/s]
  Input6 u = Input6::Zero();  ///< ū = [U1 (N), U2 U3 U4 (N·m)]
};

/// The hover trim of eq. 3.9–3.10 at position (x, y, z) [m]: zero velocity, attitude and rates,
/// U = [m g, 0, 0, 0].
TrimPoint hover_trim(const QuadrotorParams& P, const Eigen::Vector3d& position_m = Eigen::Vector3d::Zero());

/// ẋ = f(x̄, ū) + A (x − x̄) + B (u − ū) to first order.
struct Linearization {
  TrimPoint trim;                   ///< (x̄, ū), the point linearized about
  Matrix A;                         ///< ∂f/∂x, 12×12
  Matrix B;                         ///< ∂f/∂u, 12×4
  State6 f_at_trim;                 ///< f(x̄, ū): zero at an equilibrium
  double equilibrium_residual = 0;  ///< max |f(x̄, ū)|
  Eigen::Index controllability_rank = 0;  ///< numerical rank of [B AB … A¹¹B] (12 at hover)
};

/// Exact Jacobians of f at (x̄, ū) by forward-mode automatic differentiation.
/// Throws InputError (QuadrotorParams::validate) for invalid parameters.
Linearization linearize(const QuadrotorParams& P, const TrimPoint& trim);

/// linearize(P, hover_trim(P)).
Linearization linearize_hover(const QuadrotorParams& P);

/// The thesis's decoupled linear subsystems (eq. 3.16 and the script in the Anexos), each cut out
/// of the exact hover Jacobians by selecting rows and columns (so they change with the
/// parameters and carry the gyroscopic coupling):
///   altitude: states [z vz], input [U1]                         (eq. 3.46 without d_z)
///   attitude: states [vx vy φ θ ψ p q r], inputs [L M N]          (eq. 3.38 without dφ dθ dψ)
///   xy:       states [x y vx vy], inputs [φ θ] (the angles act as inputs; eq. 3.54)
/// C selects the controlled outputs: altitude [z], attitude [φ θ ψ], xy [x y]; D = 0.
struct HoverSubsystems {
  lti::StateSpace altitude;  ///< states [z vz], input [U1], output [z]
  lti::StateSpace attitude;  ///< states [vx vy φ θ ψ p q r], inputs [L M N], outputs [φ θ ψ]
  lti::StateSpace xy;        ///< states [x y vx vy], inputs [φ θ], outputs [x y]
  ///@{
  /// Names of each subsystem's states in its state order, as state_name() spells them
  /// ("z", "vz"; "vx", …, "phi", …, "r"; "x", "y", "vx", "vy").
  std::vector<std::string> altitude_states, attitude_states, xy_states;
  ///@}
  ///@{
  /// Names of each subsystem's inputs: {"U1"}, {"L", "M", "N"}, {"phi", "theta"}.
  std::vector<std::string> altitude_inputs, attitude_inputs, xy_inputs;
  ///@}
  /// Largest |entry| of the full hover A, B that couples a subsystem to states or inputs outside
  /// it (0 at hover: the split of eq. 3.16 is exact there).
  double neglected_coupling = 0.0;
};
/// The three subsystems of HoverSubsystems, cut from linearize_hover(P). Throws InputError
/// (QuadrotorParams::validate) for invalid parameters.
HoverSubsystems hover_subsystems(const QuadrotorParams& P);

/// One open-loop transfer function of eq. 3.18: output(s)/input(s) = gain / s².
struct DoubleIntegratorTf {
  std::string output;  ///< controlled output, a state name: "x", "y", "z", "phi", "theta", "psi"
  std::string input;   ///< driving input: "theta", "phi" (angles as inputs), "U1" … "U4"
  double gain = 0.0;  ///< [output unit / (input unit · s²)]
};

/// The six transfer functions of eq. 3.18 read off the hover Jacobians:
///   x/θ = −g/s², y/φ = g/s², z/U1 = −1/(m s²), φ/U2 = 1/(Ixx s²), θ/U3 = 1/(Iyy s²),
///   ψ/U4 = 1/(Izz s²).
/// Exact SISO transfer functions when Jr·Ω = 0; with the gyroscopic term the roll and pitch
/// channels are coupled (ṗ has −JrΩ q/Ixx) and these are the transfer functions with the other
/// axis held at zero, as in the thesis.
std::vector<DoubleIntegratorTf> open_loop_transfer_functions(const QuadrotorParams& P);

}  // namespace quadlab::models
