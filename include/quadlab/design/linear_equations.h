// Linear matrix equations used by the design algorithms: ordered complex Schur form, Sylvester
// and Lyapunov equations.
//
// Eigen has ComplexSchur but no reordering; `ordered_complex_schur` adds the reordering by
// adjacent swaps of 1×1 diagonal blocks with Givens rotations (the algorithm of LAPACK's ztrexc),
// which is exact up to rounding because each swap is unitary.
#pragma once

#include <functional>

#include "quadlab/core/types.h"

namespace quadlab::design {

/// Dynamic-size complex matrix of the Schur-based solvers.
using ComplexMatrix = Eigen::MatrixXcd;

/// M = U·T·Uᴴ with U unitary and T upper triangular, reordered so that the eigenvalues for which
/// `leading(λ)` is true occupy the first `n_leading` diagonal positions of T (their relative
/// order is kept).
struct OrderedSchur {
  ComplexMatrix T;              ///< upper triangular Schur factor, selected eigenvalues first
  ComplexMatrix U;              ///< unitary Schur vectors
  Eigen::Index n_leading = 0;   ///< number of selected eigenvalues (leading diagonal entries of T)
};

/// Complex Schur form M = U·T·Uᴴ of a real square matrix: Eigen's RealSchur (real arithmetic),
/// then each 2×2 block of complex-conjugate eigenvalues triangularized by one complex Givens
/// rotation (the algorithm of MATLAB's rsf2csf). Throws NumericalError if QR does not converge.
struct ComplexSchurOfReal {
  ComplexMatrix T;  ///< upper triangular Schur factor
  ComplexMatrix U;  ///< unitary Schur vectors
};
/// Computes the ComplexSchurOfReal of the real square matrix M (see the struct).
ComplexSchurOfReal complex_schur_of_real(const Eigen::Ref<const Matrix>& M);

/// Complex Schur form of the real square matrix M, reordered by `leading`.
/// Throws InputError if M is not square, NumericalError if the QR iteration does not converge.
OrderedSchur ordered_complex_schur(const Eigen::Ref<const Matrix>& M,
                                   const std::function<bool(Complex)>& leading);

/// Moves the diagonal entries of the upper triangular T selected by `leading` to the top by
/// unitary Givens swaps, updating U so that U·T·Uᴴ is unchanged. Returns their number.
Eigen::Index reorder_complex_schur(ComplexMatrix& T, ComplexMatrix& U,
                                   const std::function<bool(Complex)>& leading);

/// Solves the Sylvester equation A·X + X·B = C (A n×n, B m×m, C n×m) by the Bartels–Stewart
/// method over complex Schur forms of A and B. The solution is unique iff λᵢ(A) + μⱼ(B) ≠ 0 for
/// all eigenvalue pairs; throws NumericalError naming the offending pair when some sum is zero
/// to working precision, InputError on inconsistent sizes.
Matrix solve_sylvester(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                       const Eigen::Ref<const Matrix>& C);

/// Solves the continuous Lyapunov equation Aᵀ·X + X·A + Q = 0 (the form of the LQR cost:
/// X = ∫₀^∞ e^{Aᵀt} Q e^{At} dt when A is Hurwitz). Q symmetric n×n; the result is
/// symmetrized. Throws NumericalError if A has eigenvalues λᵢ + λⱼ = 0.
Matrix solve_lyapunov(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& Q);

/// Solves the Stein (discrete Sylvester) equation X − M·X·N = C (M n×n, N m×m, C n×m) over
/// complex Schur forms. Unique iff λᵢ(M)·μⱼ(N) ≠ 1; throws NumericalError otherwise.
Matrix solve_stein(const Eigen::Ref<const Matrix>& M, const Eigen::Ref<const Matrix>& N,
                   const Eigen::Ref<const Matrix>& C);

/// Solves the discrete Lyapunov equation X = Aᵀ·X·A + Q (X = Σ (Aᵀ)ᵏ Q Aᵏ when A is Schur
/// stable). Throws NumericalError if λᵢ(A)·λⱼ(A) = 1 for some pair.
Matrix solve_discrete_lyapunov(const Eigen::Ref<const Matrix>& A,
                               const Eigen::Ref<const Matrix>& Q);

}  // namespace quadlab::design
