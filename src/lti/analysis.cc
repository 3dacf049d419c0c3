#include "quadlab/lti/analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <numeric>

#include "quadlab/core/error.h"

namespace quadlab::lti {

ComplexVector sorted_eigenvalues(const Eigen::Ref<const Matrix>& A) {
  if (A.rows() == 0) return ComplexVector(0);
  Eigen::EigenSolver<Matrix> es(A, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) throw NumericalError("eigenvalue computation did not converge");
  ComplexVector ev = es.eigenvalues();
  std::sort(ev.data(), ev.data() + ev.size(), [](const Complex& a, const Complex& b) {
    if (a.real() != b.real()) return a.real() < b.real();
    return a.imag() < b.imag();
  });
  return ev;
}

ComplexVector poles(const StateSpace& sys) { return sorted_eigenvalues(sys.A()); }

Matrix dc_gain(const StateSpace& sys) {
  const auto nx = sys.nx();
  if (nx == 0) return sys.D();
  // Continuous: solve A X = −B; discrete: (I − A) X = B. Then G = C X + D.
  const Matrix M = sys.is_discrete() ? Matrix(Matrix::Identity(nx, nx) - sys.A()) : sys.A();
  const Matrix rhs = sys.is_discrete() ? sys.B() : Matrix(-sys.B());
  Eigen::FullPivLU<Matrix> lu(M);
  lu.setThreshold(1e-12);  // relative to the largest pivot
  if (lu.isInvertible()) return sys.C() * lu.solve(rhs) + sys.D();
  // Singular (an integrator): where the input reaches the singular direction the gain is
  // infinite; where it does not, the least-squares solution is exact.
  const Matrix X = M.completeOrthogonalDecomposition().solve(rhs);
  const Matrix resid = M * X - rhs;
  Matrix G(sys.ny(), sys.nu());
  for (Eigen::Index j = 0; j < sys.nu(); ++j) {
    const bool consistent = resid.col(j).norm() <= 1e-9 * std::max(1.0, rhs.col(j).norm());
    for (Eigen::Index i = 0; i < sys.ny(); ++i) {
      G(i, j) = consistent ? (sys.C().row(i) * X.col(j))(0) + sys.D()(i, j)
                           : std::numeric_limits<double>::infinity();
    }
  }
  return G;
}

RankResult numerical_rank(const Eigen::Ref<const Matrix>& M, double tol) {
  RankResult r;
  if (M.size() == 0) return r;
  Eigen::JacobiSVD<Matrix> svd(M);
  r.singular_values = svd.singularValues();
  const double smax = r.singular_values.size() ? r.singular_values(0) : 0.0;
  r.tolerance = tol > 0.0 ? tol
                          : static_cast<double>(std::max(M.rows(), M.cols())) * smax *
                                std::numeric_limits<double>::epsilon();
  r.rank = (r.singular_values.array() > r.tolerance).count();
  return r;
}

Matrix ctrb(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B) {
  const auto n = A.rows();
  if (A.cols() != n) throw InputError("ctrb: A must be square");
  if (B.rows() != n) throw InputError(fmt::format("ctrb: B has {} rows but A has {}", B.rows(), n));
  const auto m = B.cols();
  Matrix Co(n, n * m);
  if (n == 0) return Co;
  Co.leftCols(m) = B;
  for (Eigen::Index k = 1; k < n; ++k) Co.middleCols(k * m, m) = A * Co.middleCols((k - 1) * m, m);
  return Co;
}

Matrix obsv(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& C) {
  return ctrb(A.transpose(), C.transpose()).transpose();
}

StateSpace state_feedback(const StateSpace& sys, const Eigen::Ref<const Matrix>& K) {
  if (K.rows() != sys.nu() || K.cols() != sys.nx()) {
    throw InputError(fmt::format("K must be {}x{} (inputs x states) but is {}x{}", sys.nu(),
                                 sys.nx(), K.rows(), K.cols()));
  }
  return StateSpace(sys.A() - sys.B() * K, sys.B(), sys.C() - sys.D() * K, sys.D(), sys.Ts());
}

}  // namespace quadlab::lti
