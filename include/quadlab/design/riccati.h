// Stabilizing solutions of the continuous and discrete algebraic Riccati equations.
//
//   CARE:  AᵀX + XA − (XB + N)R⁻¹(BᵀX + Nᵀ) + Q = 0,           K = R⁻¹(BᵀX + Nᵀ)
//   DARE:  X = AᵀXA − (AᵀXB + N)(R + BᵀXB)⁻¹(BᵀXA + Nᵀ) + Q,   K = (R + BᵀXB)⁻¹(BᵀXA + Nᵀ)
//
// Sizes: A n×n, B n×m, Q n×n symmetric, R m×m symmetric positive definite, N n×m (or empty = 0).
// "Stabilizing" means every eigenvalue of A − BK has negative real part (CARE) or modulus below
// one (DARE). These functions need a stabilizable, detectable problem; design/lqr.h handles
// plants with uncontrollable modes before it calls them.
//
// Methods (see docs/design.md for the choice):
//   CARE — on the Hamiltonian H = [Ā −G; −Q̄ −Āᵀ] (Ā = A − BR⁻¹Nᵀ, Q̄ = Q − NR⁻¹Nᵀ,
//          G = BR⁻¹Bᵀ; Q̄ and G first scaled to equal norms, X rescaled afterwards):
//          * default, CareMethod::kSignFunction: the matrix sign function of H by the Newton
//            iteration with determinant scaling (Byers 1987), X from the −1 eigenspace of
//            sign(H) by a QR least-squares solve. About twice as fast as the Schur method for
//            n = 16 (bench/design_bench.cc). If an iterate is numerically singular (eigenvalues
//            on or near the imaginary axis), the iteration does not converge, or the result fails
//            the residual/stability checks, the Schur method is run instead (and diagnoses).
//          * CareMethod::kSchur: Laub's Schur method: the n stable eigenvalues of H are moved to
//            the top of its complex Schur form by Givens swaps; X = U₂₁U₁₁⁻¹.
//          Then up to `max_refinement_steps` Newton (Kleinman) steps polish X while its relative
//          residual is above `refinement_threshold`, each one Lyapunov solve, kept only if the
//          residual drops.
//   DARE — the structure-preserving doubling algorithm (SDA, Chu, Fan, Lin & Wang 2004) on the
//          symplectic pencil: quadratically convergent, never inverts A (hover models have
//          singular A), and every inverse it forms is of I + GₖHₖ with Gₖ, Hₖ ⪰ 0, which is
//          nonsingular.
#pragma once

#include "quadlab/core/types.h"

namespace quadlab::design {

/// Algorithm for the continuous Riccati equation (see the file comment).
enum class CareMethod {
  kSignFunction,  ///< Newton sign iteration on the Hamiltonian; Schur method as the fallback
  kSchur,         ///< ordered complex Schur form of the Hamiltonian (Laub)
};

/// Tolerances and algorithm choices of solve_care / solve_dare.
struct RiccatiOptions {
  /// Q and R must be symmetric to this relative tolerance (‖M − Mᵀ‖_F ≤ tol·max(1, ‖M‖_F)).
  double symmetry_tol = 1e-10;
  /// Q − N R⁻¹ Nᵀ ⪰ 0 is checked to λmin ≥ −tol·‖·‖₂; R ≻ 0 to λmin > tol·‖R‖₂.
  double definiteness_tol = 1e-12;
  /// A relative residual above this is a NumericalError (the solution is not trustworthy).
  double max_residual = 1e-8;
  /// CARE: algorithm.
  CareMethod care_method = CareMethod::kSignFunction;
  /// CARE: Newton refinement steps after the sign/Schur solution (each kept only if it helps).
  int max_refinement_steps = 2;
  /// CARE: no refinement step is taken once the relative residual is at or below this (values
  /// below 4ε mean 4ε, i.e. refine to rounding level as the Schur method always did). The
  /// default 1e-12 is above the residual floor of n ≈ 16 problems (≈ 1e-13: from the sign
  /// solution's 1.3e-13 two Newton steps reach only 7.9e-14 on bench/design_bench.cc's plant, at
  /// more than the cost of the sign iteration itself); less accurate solutions are refined.
  double refinement_threshold = 1e-12;
  /// CARE: scale Q̄ and G to equal Frobenius norms before forming the Hamiltonian.
  bool scale = true;
  /// DARE: maximum number of doubling steps.
  int max_iterations = 100;
};

/// Result of solve_care / solve_dare.
struct RiccatiSolution {
  Matrix X;                          ///< stabilizing solution, n×n symmetric
  Matrix K;                          ///< optimal gain, m×n (u = −Kx)
  ComplexVector closed_loop_poles;   ///< eig(A − BK), sorted by real part
  double residual = 0.0;             ///< ‖Riccati residual‖_F / (sum of the terms' norms)
  int iterations = 0;                ///< CARE: Newton steps kept; DARE: doubling steps
  /// CARE: the algorithm that produced X (kSchur also when the sign method fell back to it).
  CareMethod method = CareMethod::kSchur;
  /// CARE: Newton sign-iteration steps (0 when the Schur method produced X).
  int sign_iterations = 0;
};

/// Stabilizing solution of the CARE. `N` may be 0×0 (no cross term).
/// Throws InputError on wrong sizes, non-finite entries, non-symmetric Q or R, R not positive
/// definite or Q − NR⁻¹Nᵀ not positive semi-definite; NumericalError if the Hamiltonian has
/// eigenvalues on the imaginary axis (an uncontrollable or unobservable mode there), if U₁₁ is
/// singular, or if the residual exceeds `max_residual` or A − BK is not stable.
RiccatiSolution solve_care(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                           const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                           const Eigen::Ref<const Matrix>& N, const RiccatiOptions& options = {});

/// Stabilizing solution of the DARE (same argument rules as solve_care). NumericalError also when
/// the doubling iteration does not converge in `max_iterations` (a mode on the unit circle).
RiccatiSolution solve_dare(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                           const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                           const Eigen::Ref<const Matrix>& N, const RiccatiOptions& options = {});

/// Relative CARE residual of a candidate X (as reported in RiccatiSolution::residual).
double care_residual(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                     const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                     const Eigen::Ref<const Matrix>& N, const Eigen::Ref<const Matrix>& X);
/// Relative DARE residual of a candidate X.
double dare_residual(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                     const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                     const Eigen::Ref<const Matrix>& N, const Eigen::Ref<const Matrix>& X);

}  // namespace quadlab::design
