/// \file
/// Structural analysis of a state-space system: poles, DC gain, controllability/observability
/// matrices with their numerical rank, and the closed loop of a state-feedback law.
#pragma once

#include "quadlab/core/types.h"
#include "quadlab/lti/state_space.h"

namespace quadlab::lti {

/// Eigenvalues of A, sorted by real part then imaginary part (ascending).
ComplexVector poles(const StateSpace& sys);
/// Eigenvalues of the square matrix A (n × n → n), sorted as poles(); empty for a 0×0 matrix.
/// Throws NumericalError if the eigenvalue iteration does not converge.
ComplexVector sorted_eigenvalues(const Eigen::Ref<const Matrix>& A);

/// Steady-state gain G(0) = D − C A⁻¹ B (continuous) or G(1) = D + C (I − A)⁻¹ B (discrete).
/// Entries are +Inf where the system has a pole at s = 0 / z = 1 that the input excites
/// (MATLAB's dcgain convention); computed by a rank-revealing solve, never by inverting A.
Matrix dc_gain(const StateSpace& sys);

/// Result of numerical_rank.
struct RankResult {
  Eigen::Index rank = 0;    ///< number of singular values strictly above `tolerance`
  double tolerance = 0.0;   ///< the threshold used (given or MATLAB's default)
  Vector singular_values;   ///< all min(rows, cols) singular values, in decreasing order
};
/// Numerical rank by SVD: the number of singular values above
/// tol = max(rows, cols) · σ_max · eps (MATLAB's rank default) unless `tol` > 0 is given.
/// An empty matrix has rank 0 (and no singular values).
RankResult numerical_rank(const Eigen::Ref<const Matrix>& M, double tol = 0.0);

/// Controllability matrix [B, AB, …, A^{n−1}B] (nx × nx·nu).
Matrix ctrb(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B);
/// Observability matrix [C; CA; …; CA^{n−1}] (nx·ny × nx).
Matrix obsv(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& C);

/// Closed loop of u = −K x (+ v): A − B K, with the same B, C − D K and D (K is nu × nx).
/// Throws InputError if K has the wrong shape.
StateSpace state_feedback(const StateSpace& sys, const Eigen::Ref<const Matrix>& K);

}  // namespace quadlab::lti
