/// \file
/// Matrix exponential and continuous-to-discrete conversion (c2d) of state-space systems.
///
/// All three methods return a discrete system with sample time Ts whose transfer function matches
/// MATLAB/Octave's c2d for the same method. The realisation is:
///   * ZOH:    Ad = e^{AT}, Bd = ∫₀ᵀ e^{Aτ}dτ·B, Cd = C, Dd = D  (identical to MATLAB/Octave/scipy)
///   * FOH:    scipy's cont2discrete(method='foh') realisation (= MATLAB's 'foh' transfer function)
///   * Tustin: scipy's realisation (thesis 000, eq. 4.5)
///               Ad = (I − AT/2)⁻¹(I + AT/2),   Bd = (I − AT/2)⁻¹B·T,
///               Cd = C(I − AT/2)⁻¹,            Dd = D + C(I − AT/2)⁻¹B·T/2.
///             MATLAB and Octave return another realisation of the SAME transfer function
///             (B and C scaled by √T); compare transfer-function invariants (poles, Markov
///             parameters, DC gain, responses), not Bd/Cd, against them.
#pragma once

#include <string>

#include "quadlab/core/types.h"
#include "quadlab/lti/state_space.h"

namespace quadlab::lti {

/// Discretization method of c2d (see the file comment for the realisation each returns).
enum class Discretization {
  kZoh,     ///< zero-order hold: input constant over each sample interval
  kTustin,  ///< bilinear transform s = (2/T)(z − 1)/(z + 1), optionally prewarped
  kFoh,     ///< first-order hold: input linear between samples (triangle hold, non-causal)
};

/// Options of c2d.
struct C2dOptions {
  /// Tustin only: frequency [rad/s] at which the discrete and continuous frequency responses are
  /// made to match exactly (MATLAB's c2d(sys, T, opts) with PrewarpFrequency). 0: no prewarp.
  /// Must satisfy 0 ≤ prewarp < π/T. Ignored by ZOH and FOH.
  double prewarp_rad_s = 0.0;
};

/// Matrix exponential e^M of a square matrix by scaling and squaring with a diagonal Padé
/// approximant of degree 3, 5, 7, 9 or 13 chosen from the 1-norm (Higham, "The scaling and
/// squaring method for the matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26(4), 2005,
/// Algorithm 2.3 — the algorithm of MATLAB's expm and scipy.linalg.expm). Written here rather than
/// taken from Eigen's unsupported MatrixFunctions so that the workspace is under our control and
/// the same code serves the block-triangular ZOH/FOH exponentials.
/// Throws InputError if M is not square or has non-finite entries. A 0×0 matrix gives 0×0.
Matrix expm(const Eigen::Ref<const Matrix>& M);

/// The two matrices of the ZOH recursion x[k+1] = Φ x[k] + Γ u[k] (zoh_maps).
struct ZohMaps {
  Matrix Phi;    ///< Φ = e^{AT} (nx × nx)
  Matrix Gamma;  ///< Γ = ∫₀ᵀ e^{Aτ}dτ·B (nx × nu)
};
/// The ZOH maps of ẋ = Ax + Bu over one step T [s]: Φ = e^{AT} (nx × nx) and
/// Γ = ∫₀ᵀ e^{Aτ}dτ·B (nx × nu), i.e. e^{[A B; 0 0]T} = [Φ Γ; 0 I] (Van Loan 1978). Same algorithm
/// as `expm` on the (nx+nu)-square block matrix, but every product and the Padé solve use only its
/// nonzero nx-row blocks (about 40 % fewer flops for 16 states and 4 inputs).
/// Throws InputError on mismatched sizes, non-finite entries or T ≤ 0 / non-finite.
ZohMaps zoh_maps(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B, double T);

/// Discretizes a continuous system with sample time `Ts` [s] by `method`.
/// ZOH and FOH use one exponential of a block matrix ([A B; 0 0]·T for ZOH, Van Loan 1978), so
/// singular A (integrators, double integrators, integrator chains) is fine: A is never inverted.
/// Tustin solves with (I − AT/2), which is singular only if A has an eigenvalue 2/T (then
/// NumericalError).
/// Throws InputError if Ts ≤ 0 or non-finite, if `sys` is already discrete, or if the prewarp
/// frequency is negative, non-finite or ≥ π/Ts.
StateSpace c2d(const StateSpace& sys, double Ts, Discretization method,
               const C2dOptions& options = {});

/// Parses "zoh", "tustin" (or "bilinear"), "foh"; throws InputError listing the accepted names.
Discretization parse_discretization(const std::string& name);
/// "zoh", "tustin", "foh".
const char* to_string(Discretization method);

}  // namespace quadlab::lti
