#include "quadlab/design/linear_equations.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "quadlab/core/error.h"

namespace quadlab::design {
namespace {

using Index = Eigen::Index;

// Swaps the diagonal entries (k, k) and (k+1, k+1) of the upper triangular T by a unitary plane
// rotation G acting on rows/columns k, k+1 (LAPACK ztrexc): G is chosen so that
// G·[t12; t22 − t11] = [r; 0], then T ← G T Gᴴ and U ← U Gᴴ.
void swap_adjacent(ComplexMatrix& T, ComplexMatrix& U, Index k) {
  const Index n = T.rows();
  const Complex t11 = T(k, k);
  const Complex t22 = T(k + 1, k + 1);
  const Complex f = T(k, k + 1);
  const Complex g = t22 - t11;
  // Rotation [c s; −conj(s) c] with c real: c·f + s·g = r, −conj(s)·f + c·g = 0.
  double c;
  Complex s;
  const double af = std::abs(f), ag = std::abs(g);
  if (ag == 0.0) return;  // equal eigenvalues: nothing to swap
  if (af == 0.0) {
    c = 0.0;
    s = std::conj(g) / ag;
  } else {
    const double nrm = std::hypot(af, ag);
    c = af / nrm;
    s = (f / af) * std::conj(g) / nrm;
  }
  // Rows k, k+1 (columns k..n−1): [x; y] ← [c x + s y; −conj(s) x + c y].
  for (Index j = k; j < n; ++j) {
    const Complex x = T(k, j), y = T(k + 1, j);
    T(k, j) = c * x + s * y;
    T(k + 1, j) = -std::conj(s) * x + c * y;
  }
  // Columns k, k+1 (rows 0..k+1): right-multiply by Gᴴ = [c −s; conj(s) c].
  for (Index i = 0; i <= k + 1; ++i) {
    const Complex x = T(i, k), y = T(i, k + 1);
    T(i, k) = c * x + std::conj(s) * y;
    T(i, k + 1) = -s * x + c * y;
  }
  for (Index i = 0; i < U.rows(); ++i) {
    const Complex x = U(i, k), y = U(i, k + 1);
    U(i, k) = c * x + std::conj(s) * y;
    U(i, k + 1) = -s * x + c * y;
  }
  T(k + 1, k) = 0.0;
  T(k, k) = t22;
  T(k + 1, k + 1) = t11;
}

// Solves (T + shift·I)·y = rhs for upper triangular T.
void upper_solve_shifted(const ComplexMatrix& T, Complex shift, Eigen::VectorXcd& y, double tiny,
                         const char* what) {
  const Index n = T.rows();
  for (Index i = n - 1; i >= 0; --i) {
    Complex acc = y(i);
    for (Index j = i + 1; j < n; ++j) acc -= T(i, j) * y(j);
    const Complex d = T(i, i) + shift;
    if (std::abs(d) <= tiny) {
      throw NumericalError(fmt::format(
          "{}: no unique solution: eigenvalues {:.6g}{:+.6g}j and {:.6g}{:+.6g}j sum to zero",
          what, T(i, i).real(), T(i, i).imag(), shift.real(), shift.imag()));
    }
    y(i) = acc / d;
  }
}

}  // namespace

ComplexSchurOfReal complex_schur_of_real(const Eigen::Ref<const Matrix>& M) {
  const Index n = M.rows();
  ComplexSchurOfReal r;
  if (n == 0) {
    r.T.resize(0, 0);
    r.U.resize(0, 0);
    return r;
  }
  // Real Schur form in real arithmetic (several times faster than Eigen's ComplexSchur), then
  // each standardized 2×2 block is triangularized by one complex Givens rotation (MATLAB's
  // rsf2csf algorithm).
  Eigen::RealSchur<Matrix> rs(M);
  if (rs.info() != Eigen::Success) throw NumericalError("real Schur form did not converge");
  r.T = rs.matrixT().cast<Complex>();
  r.U = rs.matrixU().cast<Complex>();
  ComplexMatrix& T = r.T;
  ComplexMatrix& U = r.U;
  for (Index m = n - 1; m >= 1; --m) {
    if (T(m, m - 1) == Complex(0.0)) continue;
    const Index k = m - 1;
    // Eigenvalue of the 2×2 block minus T(m, m).
    const Complex a = T(k, k), b = T(k, m), c = T(m, k), d = T(m, m);
    const Complex tr = a + d, det = a * d - b * c;
    const Complex disc = std::sqrt(tr * tr / 4.0 - det);
    const Complex mu = tr / 2.0 + disc - d;
    const double rr = std::hypot(std::abs(mu), std::abs(c));
    const Complex cs = mu / rr, sn = c / rr;
    // G = [conj(cs) sn; −sn cs]; rows k, m of T (columns k..n−1) ← G·T.
    for (Index j = k; j < n; ++j) {
      const Complex x = T(k, j), y = T(m, j);
      T(k, j) = std::conj(cs) * x + sn * y;
      T(m, j) = -sn * x + cs * y;
    }
    // Columns k, m of T (rows 0..m) and of U ← ·Gᴴ, Gᴴ = [cs −conj(sn); conj(sn) conj(cs)].
    auto right = [&](ComplexMatrix& X, Index rows) {
      for (Index i = 0; i < rows; ++i) {
        const Complex x = X(i, k), y = X(i, m);
        X(i, k) = x * cs + y * std::conj(sn);
        X(i, m) = -x * std::conj(sn) + y * std::conj(cs);
      }
    };
    right(T, m + 1);
    right(U, n);
    T(m, k) = 0.0;
  }
  return r;
}

Index reorder_complex_schur(ComplexMatrix& T, ComplexMatrix& U,
                            const std::function<bool(Complex)>& leading) {
  const Index n = T.rows();
  Index pos = 0;
  for (Index j = 0; j < n; ++j) {
    if (!leading(T(j, j))) continue;
    for (Index k = j - 1; k >= pos; --k) swap_adjacent(T, U, k);
    ++pos;
  }
  return pos;
}

OrderedSchur ordered_complex_schur(const Eigen::Ref<const Matrix>& M,
                                   const std::function<bool(Complex)>& leading) {
  if (M.rows() != M.cols()) {
    throw InputError(fmt::format("Schur form: the matrix must be square but is {}x{}", M.rows(),
                                 M.cols()));
  }
  OrderedSchur r;
  if (M.rows() == 0) return r;
  ComplexSchurOfReal cs = complex_schur_of_real(M);
  r.T = std::move(cs.T);
  r.U = std::move(cs.U);
  r.n_leading = reorder_complex_schur(r.T, r.U, leading);
  return r;
}

Matrix solve_sylvester(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                       const Eigen::Ref<const Matrix>& C) {
  const Index n = A.rows(), m = B.rows();
  if (A.cols() != n || B.cols() != m || C.rows() != n || C.cols() != m) {
    throw InputError(fmt::format("Sylvester equation AX + XB = C: A is {}x{}, B {}x{}, C {}x{}",
                                 A.rows(), A.cols(), B.rows(), B.cols(), C.rows(), C.cols()));
  }
  if (n == 0 || m == 0) return Matrix::Zero(n, m);
  const ComplexSchurOfReal sa = complex_schur_of_real(A), sb = complex_schur_of_real(B);
  const ComplexMatrix& Ta = sa.T;
  const ComplexMatrix& Tb = sb.T;
  const ComplexMatrix F = sa.U.adjoint() * C.cast<Complex>() * sb.U;
  // Ta·Y + Y·Tb = F, column j: (Ta + tb_jj I) y_j = f_j − Σ_{k<j} y_k tb_kj.
  const double tiny = 100.0 * std::numeric_limits<double>::epsilon() *
                      (A.norm() + B.norm() + std::numeric_limits<double>::min());
  ComplexMatrix Y(n, m);
  for (Index j = 0; j < m; ++j) {
    Eigen::VectorXcd rhs = F.col(j);
    if (j > 0) rhs.noalias() -= Y.leftCols(j) * Tb.col(j).head(j);
    upper_solve_shifted(Ta, Tb(j, j), rhs, tiny, "Sylvester equation");
    Y.col(j) = rhs;
  }
  return (sa.U * Y * sb.U.adjoint()).real();
}

Matrix solve_lyapunov(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& Q) {
  const Index n = A.rows();
  if (A.cols() != n || Q.rows() != n || Q.cols() != n) {
    throw InputError(fmt::format("Lyapunov equation AᵀX + XA + Q = 0: A is {}x{}, Q {}x{}",
                                 A.rows(), A.cols(), Q.rows(), Q.cols()));
  }
  if (n == 0) return Matrix(0, 0);
  // One Schur form serves both sides: A = U T Uᴴ, Aᵀ = U Tᴴ Uᴴ (A real), so with Y = Uᴴ X U:
  // Tᴴ Y + Y T = −Uᴴ Q U; column j: (Tᴴ + t_jj I) y_j = f_j − Σ_{k<j} y_k t_kj (lower triangular).
  const ComplexSchurOfReal cs = complex_schur_of_real(A);
  const ComplexMatrix& T = cs.T;
  const ComplexMatrix& U = cs.U;
  const ComplexMatrix F = -(U.adjoint() * Q.cast<Complex>() * U);
  const double tiny = 100.0 * std::numeric_limits<double>::epsilon() *
                      (2.0 * A.norm() + std::numeric_limits<double>::min());
  ComplexMatrix Y(n, n);
  for (Index j = 0; j < n; ++j) {
    Eigen::VectorXcd y = F.col(j);
    if (j > 0) y.noalias() -= Y.leftCols(j) * T.col(j).head(j);
    const Complex tjj = T(j, j);
    for (Index i = 0; i < n; ++i) {  // forward substitution with Tᴴ (lower triangular)
      Complex acc = y(i);
      for (Index k = 0; k < i; ++k) acc -= std::conj(T(k, i)) * y(k);
      const Complex d = std::conj(T(i, i)) + tjj;
      if (std::abs(d) <= tiny) {
        throw NumericalError(fmt::format(
            "Lyapunov equation: no unique solution: eigenvalues {:.6g}{:+.6g}j and "
            "{:.6g}{:+.6g}j of A sum to zero",
            T(i, i).real(), T(i, i).imag(), tjj.real(), tjj.imag()));
      }
      y(i) = acc / d;
    }
    Y.col(j) = y;
  }
  Matrix X = (U * Y * U.adjoint()).real();
  return 0.5 * (X + X.transpose());
}

Matrix solve_stein(const Eigen::Ref<const Matrix>& M, const Eigen::Ref<const Matrix>& N,
                   const Eigen::Ref<const Matrix>& C) {
  const Index n = M.rows(), m = N.rows();
  if (M.cols() != n || N.cols() != m || C.rows() != n || C.cols() != m) {
    throw InputError(fmt::format("Stein equation X − MXN = C: M is {}x{}, N {}x{}, C {}x{}",
                                 M.rows(), M.cols(), N.rows(), N.cols(), C.rows(), C.cols()));
  }
  if (n == 0 || m == 0) return Matrix::Zero(n, m);
  const ComplexSchurOfReal sm = complex_schur_of_real(M), sn = complex_schur_of_real(N);
  const ComplexMatrix& Tm = sm.T;
  const ComplexMatrix& Tn = sn.T;
  const ComplexMatrix F = sm.U.adjoint() * C.cast<Complex>() * sn.U;
  // Y − Tm Y Tn = F, column j: (I − tn_jj Tm) y_j = f_j + Tm Σ_{k<j} y_k tn_kj.
  const double tiny = 100.0 * std::numeric_limits<double>::epsilon() *
                      (1.0 + M.norm() * N.norm());
  ComplexMatrix Y(n, m);
  for (Index j = 0; j < m; ++j) {
    Eigen::VectorXcd rhs = F.col(j);
    if (j > 0) rhs.noalias() += Tm * (Y.leftCols(j) * Tn.col(j).head(j));
    const Complex t = Tn(j, j);
    for (Index i = n - 1; i >= 0; --i) {
      Complex acc = rhs(i);
      for (Index k = i + 1; k < n; ++k) acc += t * Tm(i, k) * rhs(k);
      const Complex d = 1.0 - t * Tm(i, i);
      if (std::abs(d) <= tiny) {
        throw NumericalError(fmt::format(
            "Stein equation: no unique solution: eigenvalues {:.6g}{:+.6g}j and {:.6g}{:+.6g}j "
            "have product 1",
            Tm(i, i).real(), Tm(i, i).imag(), t.real(), t.imag()));
      }
      rhs(i) = acc / d;
    }
    Y.col(j) = rhs;
  }
  return (sm.U * Y * sn.U.adjoint()).real();
}

Matrix solve_discrete_lyapunov(const Eigen::Ref<const Matrix>& A,
                               const Eigen::Ref<const Matrix>& Q) {
  // X − Aᵀ X A = Q.
  Matrix X = solve_stein(A.transpose(), A, Q);
  return 0.5 * (X + X.transpose());
}

}  // namespace quadlab::design
