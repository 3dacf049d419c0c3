// State-feedback pole placement: find K (m×n) with eig(A − BK) = the requested poles.
//
//   * rank(B) = 1: the plant is brought to upper Hessenberg form with b ∥ e₁ by orthogonal
//     transformations (Householder + Hessenberg reduction); for each pole λ the vector x(λ)
//     with (H − λI)x ∈ span(e₁) follows from back substitution along the subdiagonal, and the
//     gain from the n linear conditions β·fᵀx(λᵢ) = e₁ᵀ(H − λᵢI)x(λᵢ). Orthogonal throughout;
//     no characteristic polynomial, no controllability-matrix inverse (unlike `acker`).
//   * rank(B) ≥ 2: robust eigenstructure assignment, Kautz, Nichols & Van Dooren (1985) method 0
//     (as scipy.signal.place_poles method 'KNV0', here in complex arithmetic with conjugate
//     pairs kept conjugate): each closed-loop eigenvector is chosen in its allowed subspace
//     S(λ) = ker U₁ᵀ(A − λI) as orthogonal as possible to the others, then
//     K = Z⁻¹U₀ᵀ(A − XΛX⁻¹) with B = [U₀ U₁][Z; 0].
//   * rank(B) = r < m (redundant inputs, e.g. the 1-DOF rig's two motors on one axis):
//     B = B_v·M with B_v = U_rΣ_r (n×r), M = V_rᵀ (r×m) from the SVD; the poles are placed for
//     (A, B_v) and K = M⁺·K_v = V_r·K_v, the minimum-norm gain with B·K = B_v·K_v
//     (thesis 000 / Octave's place; scipy refuses this case).
#pragma once

#include <string>
#include <vector>

#include "quadlab/core/types.h"
#include "quadlab/design/controllability.h"

namespace quadlab::design {

/// Options of place() and acker().
struct PlaceOptions {
  int max_iterations = 100;       ///< KNV sweeps at most
  double convergence_tol = 1e-8;  ///< relative change of |det X| that ends the KNV sweeps
  /// Rank tolerance for B (singular values ≤ tol·σ_max count as zero).
  double rank_tol = 1e-10;
  /// Poles closer than this (relative to max(1, |p|)) count as the same pole (multiplicity) and
  /// a complex pole needs a conjugate within this tolerance.
  double pole_tol = 1e-10;
  /// Staircase tolerance for the controllability check (≤ 0: default of
  /// controllability_decomposition).
  double controllability_tol = 0.0;
};

/// Result of place() and acker(): the gain and the achieved poles.
struct PlaceResult {
  Matrix K;                      ///< m×n gain, u = −Kx
  ComplexVector requested;       ///< the requested poles, sorted
  ComplexVector poles;           ///< achieved eig(A − BK), sorted
  double max_relative_error = 0; ///< max |achieved − requested| / max(1, |requested|) (matched)
  Eigen::Index rank_B = 0;       ///< numerical rank of B (redundant inputs when < m)
  int iterations = 0;            ///< KNV sweeps (0 for the single-input method)
  std::vector<std::string> warnings;  ///< e.g. a large achieved-pole error or acker's conditioning
};

/// Places the closed-loop poles `poles` (n of them). Throws InputError if the count is not n,
/// an entry is not finite, the set is not closed under complex conjugation, or a pole's
/// multiplicity exceeds rank(B); NumericalError if (A, B) is not controllable (the message
/// names the uncontrollable modes) or B is zero.
PlaceResult place(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                  const ComplexVector& poles, const PlaceOptions& options = {});

/// Ackermann's formula K = e_nᵀ·ctrb(A, b)⁻¹·φ(A) for a single input (m = 1). Offered for
/// comparison with textbooks; it loses accuracy quickly with n (ctrb is badly conditioned),
/// and a warning reports the condition number. Same rejections as place, plus InputError if
/// B has more than one column.
PlaceResult acker(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                  const ComplexVector& poles, const PlaceOptions& options = {});

/// Matches achieved to requested poles (greedy nearest) and returns the largest
/// |achieved − requested| / max(1, |requested|).
double max_pole_error(const ComplexVector& requested, const ComplexVector& achieved);

}  // namespace quadlab::design
