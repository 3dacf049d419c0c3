/// \file
/// Linear time-invariant system in state-space form.
///
/// ~~~
///   continuous (Ts == 0):  ẋ = A x + B u,      y = C x + D u
///   discrete   (Ts  > 0):  x[k+1] = A x[k] + B u[k],  y[k] = C x[k] + D u[k],  t = k·Ts
/// ~~~
///
/// Sizes: A nx×nx, B nx×nu, C ny×nx, D ny×nu. nx may be 0 (a static gain D).
/// The constructor checks the shapes and that every entry is finite, and throws InputError with a
/// message naming the matrix ("B has 3 rows but A has 2").
#pragma once

#include "quadlab/core/types.h"

namespace quadlab::lti {

/// A validated LTI system (A, B, C, D, Ts); see the file comment for the equations and sizes.
/// Immutable after construction, so every StateSpace in hand has consistent, finite matrices.
class StateSpace {
 public:
  /// Builds and validates a system. `Ts` is the sample time in seconds; 0 means continuous.
  /// Throws InputError on inconsistent shapes, non-finite entries or Ts < 0 / non-finite.
  StateSpace(Matrix A, Matrix B, Matrix C, Matrix D, double Ts = 0.0);

  /// A system with C = I (all states measured) and D = 0.
  static StateSpace full_state(Matrix A, Matrix B, double Ts = 0.0);

  const Matrix& A() const { return A_; }  ///< state matrix, nx × nx
  const Matrix& B() const { return B_; }  ///< input matrix, nx × nu
  const Matrix& C() const { return C_; }  ///< output matrix, ny × nx
  const Matrix& D() const { return D_; }  ///< feedthrough matrix, ny × nu
  /// Sample time [s]; 0 for a continuous system.
  double Ts() const { return Ts_; }
  bool is_discrete() const { return Ts_ > 0.0; }  ///< true when Ts > 0

  Eigen::Index nx() const { return A_.rows(); }  ///< number of states (may be 0)
  Eigen::Index nu() const { return B_.cols(); }  ///< number of inputs
  Eigen::Index ny() const { return C_.rows(); }  ///< number of outputs

 private:
  Matrix A_, B_, C_, D_;
  double Ts_;
};

}  // namespace quadlab::lti
