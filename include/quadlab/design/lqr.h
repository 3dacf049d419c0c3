// Linear-quadratic regulators: u = −Kx minimizing
//   continuous  J = ∫₀^∞ (xᵀQx + uᵀRu + 2xᵀNu) dt
//   discrete    J = Σₖ (xₖᵀQxₖ + uₖᵀRuₖ + 2xₖᵀNuₖ)
// for ẋ = Ax + Bu / x[k+1] = Ax[k] + Bu[k]. Sizes: A n×n, B n×m, Q n×n, R m×m, N n×m or empty.
//
// Plants that are not controllable are handled honestly (SPEC.md, thesis 001 eq. 3.44): the
// staircase decomposition (design/controllability.h) names the uncontrollable modes; if one of
// them is unstable the plant is not stabilizable (NumericalError). Otherwise the gain is computed
// exactly on the decomposition: the Riccati equation of the controllable part (A_c, B_c) gives
// S_c and K_c, and the coupling block S_cu solves the Sylvester equation
//   continuous  (A_c − B_cK_c)ᵀS_cu + S_cu·A_u = −(S_c·A_cu + Q_cu − K_cᵀN_uᵀ)
//   discrete    S_cu − (A_c − B_cK_c)ᵀS_cu·A_u = (A_c − B_cK_c)ᵀS_c·A_cu + Q_cu − K_cᵀN_uᵀ
// so K = R⁻¹[B_cᵀS_c + N_cᵀ, B_cᵀS_cu + N_uᵀ]·Tᵀ (continuous; the discrete analogue with
// R + B_cᵀS_cB_c). This is the limit of lqr(A − εI) as ε → 0, unique whenever no uncontrollable
// eigenvalue μ satisfies λ(A_c − B_cK_c) + μ = 0 (continuous) — i.e. none is unstable. A warning
// is added to the result.
#pragma once

#include <string>
#include <vector>

#include "quadlab/core/types.h"
#include "quadlab/design/controllability.h"
#include "quadlab/design/riccati.h"

namespace quadlab::design {

/// Options of lqr() and dlqr().
struct LqrOptions {
  RiccatiOptions riccati;  ///< options of the Riccati solver (method, refinement, tolerances)
  /// Staircase rank tolerance (see controllability_decomposition); ≤ 0 for the default.
  double controllability_tol = 0.0;
  /// An uncontrollable eigenvalue with Re μ ≤ tol·max(1, ‖A‖) (continuous) or
  /// |μ| ≤ 1 + tol (discrete) counts as not unstable.
  double marginal_tol = 1e-9;
};

/// Result of lqr() and dlqr(): the gain, the cost matrix, the closed-loop poles and diagnostics.
struct LqrResult {
  Matrix K;                 ///< m×n gain, u = −Kx
  /// n×n cost matrix: J* = x₀ᵀSx₀. When uncontrollable modes are not strictly stable the cost of
  /// exciting them is infinite; S is then the cost on the controllable subspace only,
  /// T_c·S_c·T_cᵀ (`cost_on_controllable_subspace_only` is true and a warning says so).
  Matrix S;
  ComplexVector poles;      ///< eig(A − BK), sorted (uncontrollable modes included, unchanged)
  double residual = 0.0;    ///< relative Riccati residual (max with the Sylvester residual)
  std::vector<std::string> warnings;  ///< human-readable warnings (uncontrollable modes, cost caveats)
  std::vector<UncontrollableMode> uncontrollable_modes;  ///< modes the staircase found uncontrollable
  bool cost_on_controllable_subspace_only = false;  ///< S covers the controllable subspace only
  Eigen::Index n_controllable = 0;  ///< dimension of the controllable subspace
};

/// Continuous LQR. `N` may be 0×0. Throws InputError on bad sizes/values, R not positive
/// definite, Q − NR⁻¹Nᵀ not positive semi-definite or non-symmetric weights; NumericalError if
/// (A, B) is not stabilizable (naming the unstable uncontrollable modes) or the Riccati solution
/// fails its checks (residual, stability).
LqrResult lqr(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
              const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
              const Eigen::Ref<const Matrix>& N, const LqrOptions& options = {});
/// Continuous LQR without cross term (N = 0) and with default options.
LqrResult lqr(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
              const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R);

/// Discrete LQR (same rules; "unstable" means |μ| > 1).
LqrResult dlqr(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
               const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
               const Eigen::Ref<const Matrix>& N, const LqrOptions& options = {});
/// Discrete LQR without cross term (N = 0) and with default options.
LqrResult dlqr(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
               const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R);

}  // namespace quadlab::design
