#include "quadlab/design/controllability.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "checks.h"
#include "quadlab/core/error.h"
#include "quadlab/design/linear_equations.h"
#include "quadlab/lti/analysis.h"

namespace quadlab::design {
namespace {

using Index = Eigen::Index;

// Reduced row echelon form of W (k×n, complex), pivoting left to right on the largest entry of
// each column among the remaining rows; entries below `tol`·max|W| count as zero.
ComplexMatrix rref(ComplexMatrix W) {
  const Index k = W.rows(), n = W.cols();
  const double tol = 1e-9 * std::max(W.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  Index row = 0;
  for (Index col = 0; col < n && row < k; ++col) {
    Index piv;
    const double best = W.col(col).tail(k - row).cwiseAbs().maxCoeff(&piv);
    if (best <= tol) continue;
    piv += row;
    W.row(row).swap(W.row(piv));
    W.row(row) /= W(row, col);
    for (Index r = 0; r < k; ++r) {
      if (r != row) W.row(r) -= W(r, col) * W.row(row);
    }
    ++row;
  }
  for (Index i = 0; i < W.rows(); ++i)
    for (Index j = 0; j < n; ++j)
      if (std::abs(W(i, j)) <= tol) W(i, j) = 0.0;
  return W;
}

}  // namespace

ControllabilityDecomposition controllability_decomposition(const Eigen::Ref<const Matrix>& A,
                                                           const Eigen::Ref<const Matrix>& B,
                                                           double tol) {
  const Index n = A.rows(), m = B.cols();
  if (A.cols() != n) throw InputError(fmt::format("A must be square but is {}x{}", n, A.cols()));
  if (B.rows() != n) throw InputError(fmt::format("B has {} rows but A has {}", B.rows(), n));
  require_finite(A, "A");
  require_finite(B, "B");
  ControllabilityDecomposition d;
  d.tolerance = tol > 0.0 ? tol
                          : 1e-10 * std::max(A.norm(), B.norm()) *
                                static_cast<double>(std::max<Index>({n, m, 1}));
  Matrix found(n, 0);
  Matrix rest = Matrix::Identity(n, n);  // orthonormal basis of the complement
  Matrix block = B;
  while (rest.cols() > 0 && block.cols() > 0) {
    const Matrix P = rest.transpose() * block;
    Eigen::JacobiSVD<Matrix> svd(P, Eigen::ComputeFullU);
    const Index r = (svd.singularValues().array() > d.tolerance).count();
    if (r == 0) break;
    const Matrix U = svd.matrixU();
    const Matrix fresh = rest * U.leftCols(r);
    Matrix grown(n, found.cols() + r);
    grown << found, fresh;
    found = std::move(grown);
    rest = (rest * U.rightCols(U.cols() - r)).eval();
    block = A * fresh;
  }
  d.n_controllable = found.cols();
  d.T.resize(n, n);
  d.T << found, rest;
  const Matrix At = d.T.transpose() * A * d.T;
  const Matrix Bt = d.T.transpose() * B;
  const Index nc = d.n_controllable, nu = n - nc;
  d.Ac = At.topLeftCorner(nc, nc);
  d.Acu = At.topRightCorner(nc, nu);
  d.Au = At.bottomRightCorner(nu, nu);
  d.Bc = Bt.topRows(nc);
  return d;
}

std::vector<UncontrollableMode> uncontrollable_modes(const ControllabilityDecomposition& d) {
  std::vector<UncontrollableMode> modes;
  const Index n = d.T.rows();
  const Index nu = n - d.n_controllable;
  if (nu == 0) return modes;
  const Matrix Tu = d.T.rightCols(nu);
  const ComplexVector ev = lti::sorted_eigenvalues(d.Au);
  const double scale = std::max(1.0, d.Au.norm());
  std::vector<bool> used(static_cast<std::size_t>(nu), false);
  for (Index i = 0; i < nu; ++i) {
    if (used[static_cast<std::size_t>(i)]) continue;
    // Group numerically equal eigenvalues (a repeated eigenvalue splits by ~√eps).
    Complex mean = 0.0;
    Index count = 0;
    for (Index j = i; j < nu; ++j) {
      if (!used[static_cast<std::size_t>(j)] && std::abs(ev(j) - ev(i)) <= 1e-6 * scale) {
        used[static_cast<std::size_t>(j)] = true;
        mean += ev(j);
        ++count;
      }
    }
    mean /= static_cast<double>(count);
    if (std::abs(mean.imag()) <= 1e-12 * scale) mean = mean.real();
    // Left eigenvectors of A_u: null space of A_uᵀ − λI.
    const ComplexMatrix M = d.Au.transpose().cast<Complex>() -
                            mean * ComplexMatrix::Identity(nu, nu);
    Eigen::JacobiSVD<ComplexMatrix> svd(M, Eigen::ComputeFullV);
    const auto& sv = svd.singularValues();
    Index dim = 0;
    for (Index k = 0; k < nu; ++k)
      if (sv(k) <= 1e-6 * scale) ++dim;
    dim = std::clamp<Index>(dim, 1, count);
    const ComplexMatrix V = svd.matrixV().rightCols(dim);       // nu × dim
    const ComplexMatrix W = rref((Tu.cast<Complex>() * V).transpose());  // dim × n
    for (Index k = 0; k < dim; ++k) {
      UncontrollableMode mode;
      mode.eigenvalue = mean;
      mode.direction = W.row(k).transpose();
      if (mean.imag() == 0.0) mode.direction = mode.direction.real().cast<Complex>();
      modes.push_back(std::move(mode));
    }
  }
  return modes;
}

std::string describe_mode(const UncontrollableMode& mode, const std::vector<std::string>& names) {
  std::string terms;
  for (Index i = 0; i < mode.direction.size(); ++i) {
    const Complex c = mode.direction(i);
    if (c == Complex(0.0)) continue;
    const std::string name =
        i < static_cast<Index>(names.size()) ? names[static_cast<std::size_t>(i)] : fmt::format("x{}", i + 1);
    if (c.imag() == 0.0) {
      terms += fmt::format("{}{:.6g}·{}", terms.empty() ? "" : (c.real() < 0 ? " − " : " + "),
                           terms.empty() ? c.real() : std::abs(c.real()), name);
    } else {
      terms += fmt::format("{}({})·{}", terms.empty() ? "" : " + ", detail::complex_str(c), name);
    }
  }
  return fmt::format("λ = {}: {}", detail::complex_str(mode.eigenvalue), terms);
}

}  // namespace quadlab::design
