#include "quadlab/design/riccati.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "checks.h"
#include "quadlab/core/error.h"
#include "quadlab/design/linear_equations.h"
#include "quadlab/lti/analysis.h"

namespace quadlab::design {
namespace {

using Index = Eigen::Index;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// The problem with the cross term folded in: Ā = A − BR⁻¹Nᵀ, Q̄ = Q − NR⁻¹Nᵀ, G = BR⁻¹Bᵀ.
struct Reduced {
  Matrix Abar, Qbar, G, N;
  Eigen::LLT<Matrix> Rllt;
};

Reduced validate_and_reduce(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                            const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                            const Eigen::Ref<const Matrix>& N, const RiccatiOptions& o) {
  const Index n = A.rows(), m = B.cols();
  require_finite(A, "A");
  require_finite(B, "B");
  if (A.cols() != n) throw InputError(fmt::format("A must be square but is {}x{}", n, A.cols()));
  if (B.rows() != n) throw InputError(fmt::format("B has {} rows but A has {}", B.rows(), n));
  if (m == 0) throw InputError("B has no columns (the plant has no inputs)");
  require_shape(Q, n, n, "Q");
  require_shape(R, m, m, "R");
  detail::require_symmetric(Q, "Q", o.symmetry_tol);
  detail::require_symmetric(R, "R", o.symmetry_tol);
  Reduced r;
  if (N.size() == 0) {
    r.N = Matrix::Zero(n, m);
  } else {
    require_shape(N, n, m, "N");
    require_finite(N, "N");
    r.N = N;
  }
  const Matrix Rs = 0.5 * (R + R.transpose());
  detail::require_positive_definite(Rs, "R", o.definiteness_tol);
  r.Rllt.compute(Rs);
  if (r.Rllt.info() != Eigen::Success) throw InputError("R must be positive definite");
  const Matrix RinvNt = r.Rllt.solve(r.N.transpose());
  const Matrix RinvBt = r.Rllt.solve(B.transpose());
  r.Abar = A - B * RinvNt;
  r.Qbar = 0.5 * (Q + Q.transpose()) - r.N * RinvNt;
  r.Qbar = (0.5 * (r.Qbar + r.Qbar.transpose())).eval();
  r.G = B * RinvBt;
  r.G = (0.5 * (r.G + r.G.transpose())).eval();
  detail::require_positive_semidefinite(r.Qbar, N.size() ? "Q − N R⁻¹ Nᵀ" : "Q",
                                        o.definiteness_tol * 1e3);
  return r;
}

Matrix care_residual_matrix(const Reduced& r, const Matrix& X) {
  Matrix Res = r.Abar.transpose() * X;
  Res += Res.transpose().eval();
  Res.noalias() -= X * r.G * X;
  Res += r.Qbar;
  return 0.5 * (Res + Res.transpose());
}

double care_relative(const Reduced& r, const Matrix& X, const Matrix& Res) {
  const double scale = r.Qbar.norm() + 2.0 * (r.Abar.transpose() * X).norm() + (X * r.G * X).norm();
  return Res.norm() / std::max(scale, std::numeric_limits<double>::min());
}

double dare_relative(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                     const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                     const Matrix& N, const Matrix& X) {
  const Matrix AtXA = A.transpose() * X * A;
  const Matrix AtXB = A.transpose() * X * B + N;
  const Matrix Rbar = R + B.transpose() * X * B;
  const Matrix term = AtXB * Rbar.ldlt().solve(AtXB.transpose());
  const Matrix Res = AtXA - X - term + Q;
  const double scale = AtXA.norm() + X.norm() + term.norm() + Q.norm();
  return Res.norm() / std::max(scale, std::numeric_limits<double>::min());
}

}  // namespace

double care_residual(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                     const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                     const Eigen::Ref<const Matrix>& N, const Eigen::Ref<const Matrix>& X) {
  const Reduced r = validate_and_reduce(A, B, Q, R, N, RiccatiOptions{});
  const Matrix Xm = X;
  return care_relative(r, Xm, care_residual_matrix(r, Xm));
}

double dare_residual(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                     const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                     const Eigen::Ref<const Matrix>& N, const Eigen::Ref<const Matrix>& X) {
  const Reduced r = validate_and_reduce(A, B, Q, R, N, RiccatiOptions{});
  return dare_relative(A, B, Q, R, r.N, X);
}

namespace {

// Laub's Schur method (the previous default, kept as RiccatiOptions::care_method = kSchur and as
// the fallback of the sign method): ordered complex Schur form of the scaled Hamiltonian H,
// Y = U₂₁U₁₁⁻¹. Throws NumericalError with the diagnosis when there is no stabilizing solution.
Matrix care_schur(const Matrix& H, Index n) {
  const OrderedSchur s = ordered_complex_schur(H, [](Complex z) { return z.real() < 0.0; });
  // Eigenvalues on (or numerically on) the imaginary axis: no stabilizing solution.
  const double axis_tol = 1e-10 * H.norm();
  for (Index i = 0; i < 2 * n; ++i) {
    const Complex z = s.T(i, i);
    if (std::abs(z.real()) <= axis_tol) {
      throw NumericalError(fmt::format(
          "the Hamiltonian has an eigenvalue on the imaginary axis ({}): (A, B) has an "
          "uncontrollable mode or (Q, A) an unobservable mode there, so no stabilizing Riccati "
          "solution exists",
          detail::complex_str(z)));
    }
  }
  if (s.n_leading != n) {
    throw NumericalError(fmt::format(
        "the Hamiltonian has {} stable eigenvalues instead of {}", s.n_leading, n));
  }
  const ComplexMatrix U11 = s.U.topLeftCorner(n, n);
  const ComplexMatrix U21 = s.U.bottomLeftCorner(n, n);
  Eigen::PartialPivLU<ComplexMatrix> lu(U11.transpose());
  if (!(lu.rcond() > 1e3 * kEps)) {
    throw NumericalError(fmt::format(
        "the stable invariant subspace of the Hamiltonian is not a graph (rcond(U11) = {:.3g}): "
        "no stabilizing Riccati solution",
        lu.rcond()));
  }
  const ComplexMatrix Xc = lu.solve(U21.transpose()).transpose();
  return Xc.real();
}

// Matrix sign function method (Roberts 1971; Byers 1987; Gardiner & Laub 1986): the Newton
// iteration Zₖ₊₁ = (Zₖ/cₖ + cₖZₖ⁻¹)/2 from Z₀ = H converges quadratically to S = sign(H), whose
// −1 eigenspace is the stable invariant subspace span[I; Y]. So (S + I)[I; Y] = 0, i.e.
//   [S₁₂; S₂₂ + I]·Y = −[S₁₁ + I; S₂₁]   (2n×n, full column rank; solved by QR).
// cₖ = |det Zₖ|^{1/2n} (determinant scaling) brings the eigenvalues' geometric mean to 1 and
// cuts the iteration count; it is switched off once the iterates settle (it would disturb the
// quadratic phase). Zₖ is Hamiltonian in exact arithmetic (the inverse of a Hamiltonian matrix is
// Hamiltonian); its structure [E F; G −Eᵀ], F = Fᵀ, G = Gᵀ, is restored after every step.
// Returns false — and the caller falls back to the Schur method, which diagnoses the problem —
// when an iterate is numerically singular (an eigenvalue on or near the imaginary axis), the
// iteration does not converge, or the extraction system is rank deficient.
bool care_sign(const Matrix& H, Index n, Matrix& Y, int& iterations) {
  const Index n2 = 2 * n;
  Matrix Z = H, Zn(n2, n2), Zi(n2, n2);
  Eigen::PartialPivLU<Matrix> lu(n2);
  bool scaling = true, last = false;
  constexpr int kMaxIterations = 100;
  iterations = 0;
  for (int k = 0; k < kMaxIterations; ++k) {
    lu.compute(Z);
    if (!(lu.rcond() > 1e-12)) return false;
    Zi = lu.inverse();
    double c = 1.0;
    if (scaling) {
      double logdet = 0.0;
      const auto& LU = lu.matrixLU();
      for (Index i = 0; i < n2; ++i) logdet += std::log(std::abs(LU(i, i)));
      c = std::exp(logdet / static_cast<double>(n2));
      if (!std::isfinite(c) || c <= 0.0) c = 1.0;
    }
    Zn = (0.5 / c) * Z + (0.5 * c) * Zi;
    // Hamiltonian structure.
    const Matrix E = 0.5 * (Zn.topLeftCorner(n, n) - Zn.bottomRightCorner(n, n).transpose());
    Zn.topLeftCorner(n, n) = E;
    Zn.bottomRightCorner(n, n) = -E.transpose();
    Zn.topRightCorner(n, n) =
        (0.5 * (Zn.topRightCorner(n, n) + Zn.topRightCorner(n, n).transpose())).eval();
    Zn.bottomLeftCorner(n, n) =
        (0.5 * (Zn.bottomLeftCorner(n, n) + Zn.bottomLeftCorner(n, n).transpose())).eval();
    if (!Zn.allFinite()) return false;
    const double change = (Zn - Z).lpNorm<1>() / std::max(Zn.lpNorm<1>(), kEps);
    Z.swap(Zn);
    ++iterations;
    if (last) break;
    if (change < 1e-2) scaling = false;
    // Quadratic phase: the error after this step is about change², so one more step reaches
    // rounding level.
    if (change <= 1e-8) last = true;
  }
  if (!last) return false;
  Matrix M(n2, n), rhs(n2, n);
  M.topRows(n) = Z.topRightCorner(n, n);
  M.bottomRows(n) = Z.bottomRightCorner(n, n);
  M.bottomRows(n).diagonal().array() += 1.0;
  rhs.topRows(n) = -Z.topLeftCorner(n, n);
  rhs.topRows(n).diagonal().array() -= 1.0;
  rhs.bottomRows(n) = -Z.bottomLeftCorner(n, n);
  Eigen::ColPivHouseholderQR<Matrix> qr(M);
  qr.setThreshold(1e3 * kEps * static_cast<double>(n2));
  if (qr.rank() != n) return false;
  Y = qr.solve(rhs);
  return Y.allFinite();
}

// The solution for a 0-state plant: X 0×0, K m×0.
RiccatiSolution empty_solution(Index m) {
  RiccatiSolution sol;
  sol.X = Matrix(0, 0);
  sol.K = Matrix(m, 0);
  return sol;
}

}  // namespace

RiccatiSolution solve_care(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                           const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                           const Eigen::Ref<const Matrix>& N, const RiccatiOptions& o) {
  const Reduced r = validate_and_reduce(A, B, Q, R, N, o);
  const Index n = A.rows();
  if (n == 0) return empty_solution(B.cols());
  RiccatiSolution sol;
  // Scaling: with α = sqrt(‖Q̄‖/‖G‖), Y = X/α solves the CARE with G·α and Q̄/α.
  double alpha = 1.0;
  if (o.scale) {
    const double nq = r.Qbar.norm(), ng = r.G.norm();
    if (nq > 0.0 && ng > 0.0) alpha = std::sqrt(nq / ng);
  }
  Matrix H(2 * n, 2 * n);
  H.topLeftCorner(n, n) = r.Abar;
  H.topRightCorner(n, n) = -alpha * r.G;
  H.bottomLeftCorner(n, n) = -r.Qbar / alpha;
  H.bottomRightCorner(n, n) = -r.Abar.transpose();

  const double refine_above = std::max(4 * kEps, o.refinement_threshold);
  // Newton refinement, residual, gain and poles. Returns an empty string when X passes the
  // checks, otherwise the reason (the caller throws it, or falls back to the Schur method).
  const auto finish = [&](Matrix X) -> std::string {
    X = (0.5 * (X + X.transpose())).eval();
    Matrix Res = care_residual_matrix(r, X);
    double rel = care_relative(r, X, Res);
    int kept = 0;
    for (int step = 0; step < o.max_refinement_steps && rel > refine_above; ++step) {
      // Newton (Kleinman): (Ā − GX)ᵀΔ + Δ(Ā − GX) + Res(X) = 0.
      const Matrix Acl = r.Abar - r.G * X;
      Matrix Xn;
      try {
        Xn = X + solve_lyapunov(Acl, Res);
      } catch (const NumericalError&) {
        break;
      }
      const Matrix Resn = care_residual_matrix(r, Xn);
      const double reln = care_relative(r, Xn, Resn);
      if (!(reln < rel)) break;
      X = Xn;
      Res = Resn;
      rel = reln;
      ++kept;
    }
    sol.X = X;
    sol.residual = rel;
    sol.iterations = kept;
    sol.K = r.Rllt.solve(B.transpose() * X + r.N.transpose());
    sol.closed_loop_poles = lti::sorted_eigenvalues(A - B * sol.K);
    if (!(rel <= o.max_residual)) {
      return fmt::format(
          "the Riccati solution is not accurate: relative residual {:.3g} exceeds {:.3g}", rel,
          o.max_residual);
    }
    for (Index i = 0; i < n; ++i) {
      if (!(sol.closed_loop_poles(i).real() < 0.0)) {
        return fmt::format("the Riccati solution is not stabilizing: A − BK has the eigenvalue {}",
                           detail::complex_str(sol.closed_loop_poles(i)));
      }
    }
    return {};
  };

  if (o.care_method == CareMethod::kSignFunction) {
    Matrix Y;
    int sign_steps = 0;
    if (care_sign(H, n, Y, sign_steps) && finish(alpha * Y).empty()) {
      sol.method = CareMethod::kSignFunction;
      sol.sign_iterations = sign_steps;
      if (sol.residual <= refine_above) return sol;
      // Refinement did not bring the sign solution below the threshold (seen on a random
      // 9-state problem: 3e-11): try the Schur method too and keep the smaller residual.
      RiccatiSolution sign_sol = sol;
      sol = RiccatiSolution{};
      try {
        if (finish(alpha * care_schur(H, n)).empty() && sol.residual < sign_sol.residual) {
          sol.method = CareMethod::kSchur;
          return sol;
        }
      } catch (const NumericalError&) {
      }
      return sign_sol;
    }
    sol = RiccatiSolution{};  // fall back to the Schur method, which diagnoses the failure
  }
  sol.method = CareMethod::kSchur;
  const std::string failure = finish(alpha * care_schur(H, n));
  if (!failure.empty()) throw NumericalError(failure);
  return sol;
}

RiccatiSolution solve_dare(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                           const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                           const Eigen::Ref<const Matrix>& N, const RiccatiOptions& o) {
  const Reduced r = validate_and_reduce(A, B, Q, R, N, o);
  const Index n = A.rows();
  if (n == 0) return empty_solution(B.cols());
  RiccatiSolution sol;
  // SDA: A₀ = Ā, G₀ = G, H₀ = Q̄;  Wₖ = I + GₖHₖ,
  //   Aₖ₊₁ = AₖWₖ⁻¹Aₖ,  Gₖ₊₁ = Gₖ + AₖWₖ⁻¹GₖAₖᵀ,  Hₖ₊₁ = Hₖ + AₖᵀHₖWₖ⁻¹Aₖ  →  Hₖ → X.
  Matrix Ak = r.Abar, Gk = r.G, Hk = r.Qbar;
  const Matrix I = Matrix::Identity(n, n);
  bool converged = false;
  int it = 0;
  for (; it < o.max_iterations; ++it) {
    Eigen::PartialPivLU<Matrix> lu(I + Gk * Hk);
    const Matrix WA = lu.solve(Ak);
    const Matrix WG = lu.solve(Gk);
    Matrix Hn = Hk + Ak.transpose() * Hk * WA;
    Matrix Gn = Gk + Ak * WG * Ak.transpose();
    Ak = Ak * WA;
    Hn = (0.5 * (Hn + Hn.transpose())).eval();
    Gn = (0.5 * (Gn + Gn.transpose())).eval();
    if (!Hn.allFinite()) break;
    const double change = (Hn - Hk).norm();
    Hk = std::move(Hn);
    Gk = std::move(Gn);
    if (change <= 8 * kEps * Hk.norm() || Ak.norm() <= kEps) {
      converged = true;
      ++it;
      break;
    }
  }
  if (!converged) {
    throw NumericalError(fmt::format(
        "the discrete Riccati doubling iteration did not converge in {} steps: the symplectic "
        "pencil has eigenvalues on the unit circle ((A, B) not stabilizable or (Q, A) not "
        "detectable there)",
        o.max_iterations));
  }
  Matrix X = Hk;
  const Matrix BtX = B.transpose() * X;
  const Matrix Rbar = R + BtX * B;
  sol.K = Rbar.ldlt().solve(BtX * A + r.N.transpose());
  sol.X = X;
  sol.iterations = it;
  sol.residual = dare_relative(A, B, Q, R, r.N, X);
  sol.closed_loop_poles = lti::sorted_eigenvalues(A - B * sol.K);
  if (!(sol.residual <= o.max_residual)) {
    throw NumericalError(fmt::format(
        "the discrete Riccati solution is not accurate: relative residual {:.3g} exceeds {:.3g}",
        sol.residual, o.max_residual));
  }
  for (Index i = 0; i < n; ++i) {
    if (!(std::abs(sol.closed_loop_poles(i)) < 1.0)) {
      throw NumericalError(fmt::format(
          "the discrete Riccati solution is not stabilizing: A − BK has the eigenvalue {} "
          "(|z| ≥ 1)",
          detail::complex_str(sol.closed_loop_poles(i))));
    }
  }
  return sol;
}

}  // namespace quadlab::design
