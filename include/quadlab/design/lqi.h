// Linear-quadratic regulator with integral action (thesis 001, section 3.3).
//
// Augmentation as the thesis: d = ∫(r − y), Ã = [A 0; −C 0], B̃ = [B; −D] (D = 0 there), and
// u = −K̃[x; d] = −K_x·x − K_i·d with K̃ = lqr(Ã, B̃, Q, R). Q is (n+p)×(n+p) (states then
// integrators), R m×m. Plants whose augmented pair is not controllable but has only marginal
// uncontrollable modes (the attitude loop) get the exact gain described in design/lqr.h.
//
// Discrete designs, two variants (JuliaControl fixed silent bugs here, PRs #139/#155):
//   * `lqi(plant)` with plant.Ts() > 0: the plant is already discrete; the accumulator is
//     d[k+1] = d[k] + Ts·(r[k] − y[k]) (design/servo.h integral_augmentation), cost Σ zᵀQz + uᵀRu.
//   * `lqi_sampled(continuous plant, Ts)`: the sampled-data design of the CONTINUOUS problem —
//     the augmented continuous plant [x; d] is discretized exactly with a zero-order hold
//     (lti::c2d) and so is the cost (Van Loan 1978: Q_d, R_d, N_d from one exponential of
//     [−Fᵀ W; 0 F]·Ts, F = [Ã B̃; 0 0], W = blkdiag-with-cross [Q N; Nᵀ R]). The integrator state
//     is the true ∫(r − y), so x₀ᵀS_d x₀ equals the continuous-time cost of the sampled loop
//     exactly, and K_d → the continuous K as Ts → 0.
#pragma once

#include "quadlab/core/types.h"
#include "quadlab/design/lqr.h"
#include "quadlab/lti/state_space.h"

namespace quadlab::design {

/// Result of lqi() and lqi_sampled(): the split gain and the LQR design it came from.
struct LqiResult {
  Matrix K;    ///< m×(n+p) = [K_x K_i]
  Matrix Kx;   ///< m×n state gain
  Matrix Ki;   ///< m×p integrator gain
  LqrResult lqr;                 ///< the design on the augmented plant (S, poles, residual, …)
  lti::StateSpace augmented;     ///< the plant the gain was designed for (discrete for lqi_sampled)
};

/// LQI of a continuous or discrete plant (see above). Throws InputError on wrong Q/R sizes and as
/// lqr/dlqr do; NumericalError if the augmented plant is not stabilizable.
LqiResult lqi(const lti::StateSpace& plant, const Eigen::Ref<const Matrix>& Q,
              const Eigen::Ref<const Matrix>& R, const LqrOptions& options = {});

/// Exact sampled-data LQI of a continuous plant for sample time `Ts` [s] (see above).
/// Throws InputError if the plant is discrete or Ts ≤ 0.
LqiResult lqi_sampled(const lti::StateSpace& continuous_plant, double Ts,
                      const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                      const LqrOptions& options = {});

/// Exact ZOH discretization of the continuous cost ∫ xᵀQx + uᵀRu + 2xᵀNu over one sample of
/// ẋ = Ax + Bu (MATLAB's lqrd): returns Q_d (n×n), R_d (m×m), N_d (n×m).
struct DiscreteCost {
  Matrix Q;  ///< n×n state weight Q_d
  Matrix R;  ///< m×m input weight R_d
  Matrix N;  ///< n×m cross weight N_d
};
/// Computes the DiscreteCost of (A, B, Q, R, N) for sample time `Ts` [s] (see the struct).
/// Throws InputError unless Ts is a positive finite number (sizes are not checked here).
DiscreteCost discretize_cost(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                             const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                             const Eigen::Ref<const Matrix>& N, double Ts);

}  // namespace quadlab::design
