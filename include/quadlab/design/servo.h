// Servo (reference-tracking) structures around a state-feedback gain.
//
//   Type-1 servo (plant with an integrator, thesis 000 section 3.4): u = −Kx + K_r·r with
//     K_r = K·N_x, where N_x solves A·N_x = 0, C·N_x = I (the equilibrium reached with u = 0 and
//     y = r). When y is the state x_j this is the column K(:, j) — the thesis's [K(1,1); K(2,1)].
//     Closed loop ẋ = (A − BK)x + B·K_r·r, y = Cx.
//   Integral servo (plant without an integrator on the output): augment with d = ∫(r − y),
//     Ã = [A 0; −C 0], B̃ = [B; −D] (thesis 001's convention), place all n + p poles for (Ã, B̃)
//     and split K̃ = [K_x  K_i]: u = −K_x·x − K_i·d. Closed loop
//     d/dt[x; d] = [A − BK_x, −BK_i; −C + DK_x, DK_i][x; d] + [0; I]r.
#pragma once

#include "quadlab/core/types.h"
#include "quadlab/design/pole_placement.h"
#include "quadlab/lti/state_space.h"

namespace quadlab::design {

/// A type-1 servo u = −Kx + K_r·r and its closed loop (see the file comment).
struct Type1Servo {
  Matrix K;            ///< m×n state gain
  Matrix Kr;           ///< m×p reference gain K·N_x
  Matrix Nx;           ///< n×p equilibrium direction (A·N_x = 0, C·N_x = I)
  lti::StateSpace closed_loop;  ///< input r, output y
};

/// Type-1 servo for a continuous `plant` (D = 0) and a given gain K (m×n). Throws InputError if
/// K has the wrong shape, D ≠ 0, or the plant has no integrator that makes y = r an equilibrium
/// with u = 0 (then use integral_servo).
Type1Servo type1_servo(const lti::StateSpace& plant, const Eigen::Ref<const Matrix>& K);

/// Augmented plant for integral action: Ã = [A 0; −C 0], B̃ = [B; −D] (continuous; d = ∫(r − y)).
/// For a discrete plant (Ts > 0) the accumulator d[k+1] = d[k] + Ts·(r[k] − y[k]):
/// Ã = [A 0; −Ts·C I], B̃ = [B; −Ts·D]; K_i then has the units of the continuous design.
lti::StateSpace integral_augmentation(const lti::StateSpace& plant);

/// An integral servo u = −K_x·x − K_i·d, d = ∫(r − y), designed by pole placement (file comment).
struct IntegralServo {
  Matrix K;   ///< m×(n+p) = [K_x K_i]
  Matrix Kx;  ///< m×n
  Matrix Ki;  ///< m×p
  PlaceResult placement;        ///< the placement on the augmented plant (achieved poles …)
  lti::StateSpace closed_loop;  ///< input r (p), output y (p), states [x; d]
};

/// Integral servo by pole placement of the n + p augmented poles. Throws as `place` does, and
/// NumericalError if the augmented plant is not controllable (e.g. a plant zero at s = 0).
IntegralServo integral_servo(const lti::StateSpace& plant, const ComplexVector& poles,
                             const PlaceOptions& options = {});

/// The closed loop of u = −K_x·x − K_i·d on the augmented plant, with reference input r.
lti::StateSpace integral_closed_loop(const lti::StateSpace& plant, const Eigen::Ref<const Matrix>& Kx,
                                     const Eigen::Ref<const Matrix>& Ki);

}  // namespace quadlab::design
