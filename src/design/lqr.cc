#include "quadlab/design/lqr.h"

#include <fmt/format.h>

#include <cmath>

#include "checks.h"
#include "quadlab/core/error.h"
#include "quadlab/design/linear_equations.h"
#include "quadlab/lti/analysis.h"

namespace quadlab::design {
namespace {

using Index = Eigen::Index;

enum class Time { kContinuous, kDiscrete };

LqrResult regulate(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                   const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                   const Eigen::Ref<const Matrix>& N, const LqrOptions& o, Time time) {
  const Index n = A.rows();
  const Index m = B.cols();
  const auto solve = [&](const auto& a, const auto& b, const auto& q, const auto& r,
                         const auto& nn) {
    return time == Time::kContinuous ? solve_care(a, b, q, r, nn, o.riccati)
                                     : solve_dare(a, b, q, r, nn, o.riccati);
  };
  // The Riccati solvers validate sizes, symmetry and definiteness; do the controllability
  // analysis only after a cheap shape check so that shape errors are reported first.
  if (A.cols() != n) throw InputError(fmt::format("A must be square but is {}x{}", n, A.cols()));
  if (B.rows() != n) throw InputError(fmt::format("B has {} rows but A has {}", B.rows(), n));
  const ControllabilityDecomposition d = controllability_decomposition(A, B, o.controllability_tol);
  LqrResult res;
  res.n_controllable = d.n_controllable;
  if (d.n_controllable == n) {
    RiccatiSolution s = solve(A, B, Q, R, N);
    res.K = std::move(s.K);
    res.S = std::move(s.X);
    res.poles = std::move(s.closed_loop_poles);
    res.residual = s.residual;
    return res;
  }
  // --- uncontrollable modes -----------------------------------------------------------------
  res.uncontrollable_modes = uncontrollable_modes(d);
  const double scale = std::max(1.0, A.norm());
  std::string unstable;
  bool all_strictly_stable = true;
  const ComplexVector mu = lti::sorted_eigenvalues(d.Au);
  for (Index i = 0; i < mu.size(); ++i) {
    const bool bad = time == Time::kContinuous ? mu(i).real() > o.marginal_tol * scale
                                               : std::abs(mu(i)) > 1.0 + o.marginal_tol;
    const bool strict = time == Time::kContinuous ? mu(i).real() < -o.marginal_tol * scale
                                                  : std::abs(mu(i)) < 1.0 - o.marginal_tol;
    if (!strict) all_strictly_stable = false;
    if (bad) unstable += (unstable.empty() ? "" : ", ") + detail::complex_str(mu(i));
  }
  std::string names;
  for (const auto& mode : res.uncontrollable_modes) {
    names += (names.empty() ? "" : "; ") + describe_mode(mode);
  }
  if (!unstable.empty()) {
    throw NumericalError(fmt::format(
        "(A, B) is not stabilizable: controllability rank {} of {}, unstable uncontrollable "
        "eigenvalue(s) {}; uncontrollable modes: {}",
        d.n_controllable, n, unstable, names));
  }
  const Index nc = d.n_controllable, nu = n - nc;
  const Matrix& T = d.T;
  const Matrix Qz = T.transpose() * Q * T;
  const Matrix Nfull = N.size() == 0 ? Matrix(Matrix::Zero(n, m)) : Matrix(N);
  if (N.size() != 0) require_shape(N, n, m, "N");
  require_shape(Q, n, n, "Q");
  const Matrix Nz = T.transpose() * Nfull;
  const Matrix Q11 = Qz.topLeftCorner(nc, nc), Q12 = Qz.topRightCorner(nc, nu);
  const Matrix N1 = Nz.topRows(nc), N2 = Nz.bottomRows(nu);
  Matrix K1, S11, S12;
  double residual = 0.0;
  if (nc > 0) {
    // Validate the full weights first (symmetry, definiteness) with the real sizes.
    detail::require_symmetric(Q, "Q", o.riccati.symmetry_tol);
    if (N.size() == 0) detail::require_positive_semidefinite(Q, "Q", 1e-9);
    RiccatiSolution s = solve(d.Ac, d.Bc, 0.5 * (Q11 + Q11.transpose()), R, N1);
    K1 = s.K;
    S11 = s.X;
    residual = s.residual;
    const Matrix Acl = d.Ac - d.Bc * K1;
    Matrix rhs;
    if (time == Time::kContinuous) {
      rhs = -(S11 * d.Acu + Q12 - K1.transpose() * N2.transpose());
      S12 = solve_sylvester(Acl.transpose(), d.Au, rhs);
      const Matrix r = Acl.transpose() * S12 + S12 * d.Au - rhs;
      residual = std::max(residual, r.norm() / std::max(rhs.norm(), 1e-300));
    } else {
      rhs = Acl.transpose() * S11 * d.Acu + Q12 - K1.transpose() * N2.transpose();
      S12 = solve_stein(Acl.transpose(), d.Au, rhs);
      const Matrix r = S12 - Acl.transpose() * S12 * d.Au - rhs;
      residual = std::max(residual, r.norm() / std::max(rhs.norm(), 1e-300));
    }
  } else {
    S11 = Matrix(0, 0);
    S12 = Matrix(0, nu);
    K1 = Matrix(m, 0);
    require_shape(R, m, m, "R");
    detail::require_positive_definite(R, "R", o.riccati.definiteness_tol);
  }
  // Gain in z coordinates, then K = K_z Tᵀ.
  Matrix Kz(m, n);
  const Eigen::LDLT<Matrix> Rl(time == Time::kContinuous
                                   ? Matrix(R)
                                   : Matrix(R + d.Bc.transpose() * S11 * d.Bc));
  Kz.leftCols(nc) = K1;
  if (time == Time::kContinuous) {
    Kz.rightCols(nu) = Rl.solve(d.Bc.transpose() * S12 + N2.transpose());
  } else {
    Kz.rightCols(nu) =
        Rl.solve(d.Bc.transpose() * (S11 * d.Acu + S12 * d.Au) + N2.transpose());
  }
  res.K = Kz * T.transpose();
  res.poles = lti::sorted_eigenvalues(A - B * res.K);
  res.residual = residual;
  res.warnings.push_back(fmt::format(
      "(A, B) is not controllable (rank {} of {}); the uncontrollable modes are not unstable, so "
      "the gain was computed from the Riccati equation of the controllable part and a Sylvester "
      "equation for the coupling (the limit of the design for A − εI as ε → 0); the closed loop "
      "keeps the uncontrollable eigenvalue(s); uncontrollable modes: {}",
      nc, n, names));
  if (all_strictly_stable) {
    // Full cost matrix from the closed loop: A_clᵀS + SA_cl + Q − NK − KᵀNᵀ + KᵀRK = 0 (or the
    // discrete Stein analogue).
    const Matrix W = Q - Nfull * res.K - res.K.transpose() * Nfull.transpose() +
                     res.K.transpose() * R * res.K;
    const Matrix Acl = A - B * res.K;
    res.S = time == Time::kContinuous ? solve_lyapunov(Acl, W) : solve_discrete_lyapunov(Acl, W);
  } else {
    const Matrix Tc = T.leftCols(nc);
    res.S = Tc * S11 * Tc.transpose();
    res.S = (0.5 * (res.S + res.S.transpose())).eval();
    res.cost_on_controllable_subspace_only = true;
    res.warnings.push_back(
        "the uncontrollable modes are not strictly stable, so the cost of an initial state that "
        "excites them is infinite; S is reported on the controllable subspace only (x0ᵀSx0 is the "
        "optimal cost for x0 in that subspace)");
  }
  return res;
}

}  // namespace

LqrResult lqr(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
              const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
              const Eigen::Ref<const Matrix>& N, const LqrOptions& options) {
  return regulate(A, B, Q, R, N, options, Time::kContinuous);
}
LqrResult lqr(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
              const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R) {
  return regulate(A, B, Q, R, Matrix(0, 0), LqrOptions{}, Time::kContinuous);
}
LqrResult dlqr(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
               const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
               const Eigen::Ref<const Matrix>& N, const LqrOptions& options) {
  return regulate(A, B, Q, R, N, options, Time::kDiscrete);
}
LqrResult dlqr(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
               const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R) {
  return regulate(A, B, Q, R, Matrix(0, 0), LqrOptions{}, Time::kDiscrete);
}

}  // namespace quadlab::design
