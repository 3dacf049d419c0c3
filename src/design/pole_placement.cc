#include "quadlab/design/pole_placement.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "checks.h"
#include "quadlab/core/error.h"
#include "quadlab/design/linear_equations.h"
#include "quadlab/lti/analysis.h"

namespace quadlab::design {
namespace {

using Index = Eigen::Index;
using CVector = Eigen::VectorXcd;

ComplexVector sorted(ComplexVector p) {
  std::sort(p.data(), p.data() + p.size(), [](const Complex& a, const Complex& b) {
    if (a.real() != b.real()) return a.real() < b.real();
    return a.imag() < b.imag();
  });
  return p;
}

bool close(Complex a, Complex b, double tol) {
  return std::abs(a - b) <= tol * std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

// Validates the pole set and returns it ordered so that each complex pole with Im > 0 is
// immediately followed by its conjugate (made exactly conjugate); real poles made exactly real.
ComplexVector check_poles(const ComplexVector& p, Index n, Index rank_b, const PlaceOptions& o) {
  if (p.size() != n) {
    throw InputError(fmt::format("expected {} poles (one per state) but got {}", n, p.size()));
  }
  for (Index i = 0; i < n; ++i) {
    if (!std::isfinite(p(i).real()) || !std::isfinite(p(i).imag())) {
      throw InputError(fmt::format("pole {} is not finite", i));
    }
  }
  std::vector<bool> used(static_cast<std::size_t>(n), false);
  ComplexVector out(n);
  Index k = 0;
  for (Index i = 0; i < n; ++i) {
    if (used[static_cast<std::size_t>(i)]) continue;
    const Complex z = p(i);
    const double scale = std::max(1.0, std::abs(z));
    if (std::abs(z.imag()) <= o.pole_tol * scale) {
      used[static_cast<std::size_t>(i)] = true;
      out(k++) = z.real();
      continue;
    }
    Index partner = -1;
    for (Index j = 0; j < n; ++j) {
      if (j != i && !used[static_cast<std::size_t>(j)] && close(p(j), std::conj(z), o.pole_tol)) {
        partner = j;
        break;
      }
    }
    if (partner < 0) {
      throw InputError(fmt::format(
          "the poles are not closed under complex conjugation: {} has no conjugate partner "
          "(a real gain cannot place it)",
          detail::complex_str(z)));
    }
    used[static_cast<std::size_t>(i)] = used[static_cast<std::size_t>(partner)] = true;
    const Complex up(z.real(), std::abs(z.imag()));
    out(k++) = up;
    out(k++) = std::conj(up);
  }
  for (Index i = 0; i < n; ++i) {
    Index mult = 0;
    for (Index j = 0; j < n; ++j)
      if (close(out(i), out(j), o.pole_tol)) ++mult;
    if (mult > rank_b) {
      throw InputError(fmt::format(
          "pole {} has multiplicity {} but rank(B) = {}: state feedback can assign a pole at "
          "most rank(B) times",
          detail::complex_str(out(i)), mult, rank_b));
    }
  }
  return out;
}

void require_controllable(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                          const PlaceOptions& o) {
  const auto d = controllability_decomposition(A, B, o.controllability_tol);
  if (d.n_controllable == A.rows()) return;
  std::string names;
  for (const auto& mode : uncontrollable_modes(d)) {
    names += (names.empty() ? "" : "; ") + describe_mode(mode);
  }
  throw NumericalError(fmt::format(
      "(A, B) is not controllable (rank {} of {}): the eigenvalues of its uncontrollable modes "
      "cannot be moved; uncontrollable modes: {}",
      d.n_controllable, A.rows(), names));
}

// Real matrix with eigenvalues `p` (ordered as from check_poles): 2×2 blocks for pairs.
Matrix real_block_diagonal(const ComplexVector& p) {
  const Index n = p.size();
  Matrix M = Matrix::Zero(n, n);
  for (Index i = 0; i < n; ++i) {
    if (p(i).imag() != 0.0) {
      M(i, i) = M(i + 1, i + 1) = p(i).real();
      M(i, i + 1) = p(i).imag();
      M(i + 1, i) = -p(i).imag();
      ++i;
    } else {
      M(i, i) = p(i).real();
    }
  }
  return M;
}

// Single input: b (n×1), controllable.
Matrix place_single(const Matrix& A, const Matrix& b, const ComplexVector& p) {
  const Index n = A.rows();
  // U₁ᵀb = β e₁ (Householder), then Hessenberg reduction that keeps e₁.
  Eigen::HouseholderQR<Matrix> qr(b);
  const Matrix Q1 = qr.householderQ();
  const double beta = (Q1.transpose() * b)(0, 0);
  const Matrix A1 = Q1.transpose() * A * Q1;
  Eigen::HessenbergDecomposition<Matrix> hd(A1);
  const Matrix H = hd.matrixH();
  const Matrix U = Q1 * Matrix(hd.matrixQ());
  // x(λ): x_n = 1, x_{k} = −(Σ_{j>k} h_{k+1,j} x_j − λ x_{k+1}) / h_{k+1,k} (0-based rows).
  ComplexMatrix X(n, n);
  CVector rhs(n);
  for (Index i = 0; i < n; ++i) {
    const Complex lam = p(i);
    CVector x(n);
    x(n - 1) = 1.0;
    for (Index k = n - 2; k >= 0; --k) {
      Complex acc = -lam * x(k + 1);
      for (Index j = k + 1; j < n; ++j) acc += H(k + 1, j) * x(j);
      x(k) = -acc / H(k + 1, k);
    }
    Complex pv = -lam * x(0);
    for (Index j = 0; j < n; ++j) pv += H(0, j) * x(j);
    const double s = x.norm();
    X.row(i) = x.transpose() / s;
    rhs(i) = pv / (s * beta);
  }
  Eigen::PartialPivLU<ComplexMatrix> lu(X);
  const CVector f = lu.solve(rhs);
  return f.real().transpose() * U.transpose();
}

// Several inputs, B full column rank r ≥ 2: KNV method 0.
Matrix place_knv(const Matrix& A, const Matrix& B, const ComplexVector& p, const PlaceOptions& o,
                 int& iterations) {
  const Index n = A.rows(), r = B.cols();
  Eigen::HouseholderQR<Matrix> qr(B);
  const Matrix Qf = qr.householderQ();
  const Matrix U0 = Qf.leftCols(r), U1 = Qf.rightCols(n - r);
  const Matrix Z = qr.matrixQR().topRows(r).triangularView<Eigen::Upper>();
  iterations = 0;
  Matrix M;
  if (r == n) {
    M = real_block_diagonal(p);
  } else {
    // Allowed eigenvector subspaces S(λ) = ker U₁ᵀ(A − λI), orthonormal bases (n×r).
    std::vector<ComplexMatrix> S(static_cast<std::size_t>(n));
    for (Index i = 0; i < n; ++i) {
      const ComplexMatrix W =
          (U1.transpose() * (A.cast<Complex>() - p(i) * ComplexMatrix::Identity(n, n))).adjoint();
      Eigen::HouseholderQR<ComplexMatrix> wq(W);  // n × (n − r)
      const ComplexMatrix Qw = wq.householderQ();
      S[static_cast<std::size_t>(i)] = Qw.rightCols(r);
    }
    // Initial vectors: the k-th occurrence of a repeated pole takes the k-th basis vector.
    ComplexMatrix X(n, n);
    for (Index i = 0; i < n; ++i) {
      Index occ = 0;
      for (Index j = 0; j < i; ++j)
        if (close(p(j), p(i), o.pole_tol)) ++occ;
      X.col(i) = S[static_cast<std::size_t>(i)].col(occ % r);
      if (i > 0 && p(i).imag() < 0.0) X.col(i) = X.col(i - 1).conjugate();
    }
    double det_prev = std::abs(X.determinant());
    for (int sweep = 0; sweep < o.max_iterations; ++sweep) {
      for (Index j = 0; j < n; ++j) {
        if (p(j).imag() < 0.0) continue;  // set together with its partner
        ComplexMatrix Y(n, n - 1);
        Y << X.leftCols(j), X.rightCols(n - 1 - j);
        Eigen::HouseholderQR<ComplexMatrix> yq(Y);
        const ComplexMatrix Qy = yq.householderQ();
        const CVector y = Qy.col(n - 1);  // orthogonal to the other n − 1 vectors
        const ComplexMatrix& Sj = S[static_cast<std::size_t>(j)];
        CVector x = Sj * (Sj.adjoint() * y);
        const double nx = x.norm();
        if (nx < 1e-12) continue;  // y ⟂ S(λ): keep the old vector
        x /= nx;
        X.col(j) = x;
        if (p(j).imag() > 0.0) X.col(j + 1) = x.conjugate();
      }
      ++iterations;
      const double det = std::abs(X.determinant());
      if (std::abs(det - det_prev) <= o.convergence_tol * std::max(det, 1e-300)) break;
      det_prev = det;
    }
    // M = XΛX⁻¹ (real up to rounding): solve Xᵀ Mᵀ = (XΛ)ᵀ.
    ComplexMatrix XL = X;
    for (Index i = 0; i < n; ++i) XL.col(i) *= p(i);
    Eigen::PartialPivLU<ComplexMatrix> lu(X.transpose());
    M = lu.solve(XL.transpose()).transpose().real();
  }
  const Matrix rhs = U0.transpose() * (A - M);
  return Z.triangularView<Eigen::Upper>().solve(rhs);
}

struct Prepared {
  Index rank = 0;
  Matrix Bv, Vr;  // B = Bv·Vrᵀ
  ComplexVector poles;
};

Prepared prepare(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                 const ComplexVector& poles, const PlaceOptions& o) {
  const Index n = A.rows();
  if (A.cols() != n) throw InputError(fmt::format("A must be square but is {}x{}", n, A.cols()));
  if (B.rows() != n) throw InputError(fmt::format("B has {} rows but A has {}", B.rows(), n));
  if (B.cols() == 0) throw InputError("B has no columns (the plant has no inputs)");
  require_finite(A, "A");
  require_finite(B, "B");
  Prepared pr;
  Eigen::JacobiSVD<Matrix> svd(B, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  const double smax = sv.size() ? sv(0) : 0.0;
  pr.rank = (sv.array() > o.rank_tol * smax).count();
  if (smax == 0.0) pr.rank = 0;
  if (pr.rank == 0) throw NumericalError("B is zero: no pole can be moved");
  pr.poles = check_poles(poles, n, pr.rank, o);
  require_controllable(A, B, o);
  pr.Bv = svd.matrixU().leftCols(pr.rank) * sv.head(pr.rank).asDiagonal();
  pr.Vr = svd.matrixV().leftCols(pr.rank);
  return pr;
}

}  // namespace

double max_pole_error(const ComplexVector& requested, const ComplexVector& achieved) {
  std::vector<bool> used(static_cast<std::size_t>(achieved.size()), false);
  double worst = 0.0;
  for (Index i = 0; i < requested.size(); ++i) {
    Index best = -1;
    double bd = std::numeric_limits<double>::infinity();
    for (Index j = 0; j < achieved.size(); ++j) {
      if (used[static_cast<std::size_t>(j)]) continue;
      const double d = std::abs(achieved(j) - requested(i));
      if (d < bd) {
        bd = d;
        best = j;
      }
    }
    if (best < 0) return std::numeric_limits<double>::infinity();
    used[static_cast<std::size_t>(best)] = true;
    worst = std::max(worst, bd / std::max(1.0, std::abs(requested(i))));
  }
  return worst;
}

PlaceResult place(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                  const ComplexVector& poles, const PlaceOptions& o) {
  const Prepared pr = prepare(A, B, poles, o);
  PlaceResult res;
  res.rank_B = pr.rank;
  const Matrix Am = A;
  Matrix Kv;
  if (pr.rank == 1) {
    Kv = place_single(Am, pr.Bv, pr.poles);
  } else {
    Kv = place_knv(Am, pr.Bv, pr.poles, o, res.iterations);
  }
  if (pr.rank < B.cols()) {
    res.warnings.push_back(fmt::format(
        "B has rank {} with {} inputs (redundant inputs): the poles were placed for {} virtual "
        "input(s) v = M·u (B = B_v·M) and distributed with the minimum-norm allocation K = M⁺·K_v",
        pr.rank, B.cols(), pr.rank));
  }
  res.K = pr.Vr * Kv;
  res.requested = sorted(pr.poles);
  res.poles = lti::sorted_eigenvalues(A - B * res.K);
  res.max_relative_error = max_pole_error(res.requested, res.poles);
  if (res.max_relative_error > 1e-6) {
    res.warnings.push_back(fmt::format(
        "the achieved poles differ from the requested ones by up to {:.3g} (relative): the "
        "assignment is ill-conditioned",
        res.max_relative_error));
  }
  return res;
}

PlaceResult acker(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                  const ComplexVector& poles, const PlaceOptions& o) {
  if (B.cols() != 1) {
    throw InputError(fmt::format(
        "acker needs a single input but B has {} columns; use place", B.cols()));
  }
  const Prepared pr = prepare(A, B, poles, o);
  const Index n = A.rows();
  // φ(s) = Π (s − pᵢ), real coefficients c₀ sⁿ + … + c_n, then φ(A) by Horner.
  Eigen::VectorXcd c = Eigen::VectorXcd::Zero(n + 1);
  c(0) = 1.0;
  for (Index i = 0; i < n; ++i) {
    for (Index k = i + 1; k >= 1; --k) c(k) -= pr.poles(i) * c(k - 1);
  }
  Matrix phi = Matrix::Zero(n, n);
  for (Index k = 0; k <= n; ++k) {
    phi = phi * A;
    phi.diagonal().array() += c(k).real();
  }
  const Matrix Co = lti::ctrb(A, B);
  Eigen::FullPivLU<Matrix> lu(Co.transpose());
  Vector en = Vector::Zero(n);
  en(n - 1) = 1.0;
  const Vector w = lu.solve(en);
  PlaceResult res;
  res.rank_B = 1;
  res.K = w.transpose() * phi;
  res.requested = sorted(pr.poles);
  res.poles = lti::sorted_eigenvalues(A - B * res.K);
  res.max_relative_error = max_pole_error(res.requested, res.poles);
  Eigen::JacobiSVD<Matrix> svd(Co);
  const auto& sv = svd.singularValues();
  const double cond = sv(0) / sv(sv.size() - 1);
  if (cond > 1e8) {
    res.warnings.push_back(fmt::format(
        "ctrb(A, B) has condition number {:.3g}: Ackermann's formula is inaccurate here, use "
        "place",
        cond));
  }
  if (res.max_relative_error > 1e-6) {
    res.warnings.push_back(fmt::format(
        "the achieved poles differ from the requested ones by up to {:.3g} (relative)",
        res.max_relative_error));
  }
  return res;
}

}  // namespace quadlab::design
