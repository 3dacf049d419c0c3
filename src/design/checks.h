// Input checks shared by the design algorithms (private to src/design).
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "quadlab/core/error.h"
#include "quadlab/core/types.h"

namespace quadlab::design::detail {

/// Throws InputError unless M is square, finite and symmetric to `rel_tol`·max(1, ‖M‖_F).
inline void require_symmetric(const Eigen::Ref<const Matrix>& M, const std::string& what,
                              double rel_tol) {
  require_finite(M, what);
  if (M.rows() != M.cols()) {
    throw InputError(fmt::format("{} must be square but is {}x{}", what, M.rows(), M.cols()));
  }
  const double asym = (M - M.transpose()).norm();
  if (asym > rel_tol * std::max(1.0, M.norm())) {
    throw InputError(fmt::format(
        "{} must be symmetric: ‖{} − {}ᵀ‖ = {:.3g} exceeds the tolerance {:.3g}", what, what, what,
        asym, rel_tol * std::max(1.0, M.norm())));
  }
}

/// Smallest eigenvalue of the symmetric part of M.
inline double min_eigenvalue(const Eigen::Ref<const Matrix>& M) {
  if (M.rows() == 0) return 0.0;
  Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

/// Throws InputError unless the symmetric M is positive definite (λmin > rel_tol·‖M‖₂).
inline void require_positive_definite(const Eigen::Ref<const Matrix>& M, const std::string& what,
                                      double rel_tol) {
  Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly);
  const auto& ev = es.eigenvalues();
  const double lmax = ev.cwiseAbs().maxCoeff();
  if (!(ev(0) > rel_tol * lmax) || lmax == 0.0) {
    throw InputError(fmt::format(
        "{} must be positive definite but its smallest eigenvalue is {:.6g}", what, ev(0)));
  }
}

/// Throws InputError unless the symmetric M is positive semi-definite (λmin ≥ −rel_tol·‖M‖₂).
inline void require_positive_semidefinite(const Eigen::Ref<const Matrix>& M,
                                          const std::string& what, double rel_tol) {
  if (M.rows() == 0) return;
  Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly);
  const auto& ev = es.eigenvalues();
  const double lmax = std::max(ev.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  if (ev(0) < -rel_tol * lmax) {
    throw InputError(fmt::format(
        "{} must be positive semi-definite but its smallest eigenvalue is {:.6g}", what, ev(0)));
  }
}

inline std::string complex_str(Complex z) {
  if (z.imag() == 0.0) return fmt::format("{:.6g}", z.real());
  return fmt::format("{:.6g}{:+.6g}j", z.real(), z.imag());
}

}  // namespace quadlab::design::detail
