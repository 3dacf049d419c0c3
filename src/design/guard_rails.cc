#include "quadlab/design/guard_rails.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "quadlab/core/error.h"
#include "quadlab/design/linear_equations.h"
#include "quadlab/design/riccati.h"
#include "quadlab/lti/analysis.h"

namespace quadlab::design {
namespace {

using Index = Eigen::Index;

double spectral_norm(const Matrix& M) {
  if (M.size() == 0) return 0.0;
  Eigen::JacobiSVD<Matrix> svd(M);
  return svd.singularValues()(0);
}

// Largest |pᵢ| [rad/s]; throws InputError for a non-finite pole or sample time.
double fastest_pole(const ComplexVector& poles, double Ts_s, const char* what) {
  if (!(std::isfinite(Ts_s) && Ts_s > 0.0)) {
    throw InputError(fmt::format("{}: the sample time must be finite and > 0 s but is {}", what, Ts_s));
  }
  double w = 0.0;
  for (Index i = 0; i < poles.size(); ++i) {
    if (!(std::isfinite(poles(i).real()) && std::isfinite(poles(i).imag()))) {
      throw InputError(fmt::format("{}: pole {} is not finite", what, i + 1));
    }
    w = std::max(w, std::abs(poles(i)));
  }
  return w;
}

// ‖Ω⁻¹‖₂ for Ω(Z) = AᵀZ + ZA on n×n matrices (Frobenius norm): exactly from the Kronecker
// matrix I⊗Aᵀ + Aᵀ⊗I for small n, otherwise by power iteration on Ω⁻*Ω⁻¹ with Sylvester solves
// (a lower estimate that converges to the value). +∞ when Ω is singular.
double inverse_lyapunov_operator_norm(const Matrix& A) {
  const Index n = A.rows();
  if (n == 0) return 0.0;
  if (n <= 10) {
    const Matrix I = Matrix::Identity(n, n);
    Matrix K = Matrix::Zero(n * n, n * n);
    for (Index j = 0; j < n; ++j) {
      for (Index i = 0; i < n; ++i) {
        // Block (i, j) of I⊗Aᵀ is δᵢⱼAᵀ; of Aᵀ⊗I it is A(j, i)·I.
        K.block(i * n, j * n, n, n) = A(j, i) * I;
        if (i == j) K.block(i * n, j * n, n, n) += A.transpose();
      }
    }
    Eigen::JacobiSVD<Matrix> svd(K);
    const double smin = svd.singularValues()(n * n - 1);
    return smin > 0.0 ? 1.0 / smin : std::numeric_limits<double>::infinity();
  }
  try {
    Matrix V = Matrix::Identity(n, n);
    V(0, n - 1) = 0.5;  // not symmetric: the power iteration must explore the whole space
    V /= V.norm();
    double est = 0.0;
    for (int it = 0; it < 50; ++it) {
      const Matrix W = solve_sylvester(A.transpose(), A, V);   // Ω⁻¹V
      const Matrix U = solve_sylvester(A, A.transpose(), W);   // Ω⁻*Ω⁻¹V
      const double nu = U.norm();
      const double next = std::sqrt(nu);
      if (!std::isfinite(next)) return std::numeric_limits<double>::infinity();
      V = U / nu;
      const bool settled = std::abs(next - est) <= 1e-6 * next;
      est = next;
      if (settled) break;
    }
    return est;
  } catch (const NumericalError&) {
    return std::numeric_limits<double>::infinity();
  }
}

struct CareTerms {
  Matrix Abar, Qbar, G;
};

CareTerms care_terms(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                     const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                     const Eigen::Ref<const Matrix>& N, const Eigen::Ref<const Matrix>& X) {
  const Index n = A.rows(), m = B.cols();
  require_shape(A, n, n, "A");
  require_shape(B, n, m, "B");
  require_shape(Q, n, n, "Q");
  require_shape(R, m, m, "R");
  require_shape(X, n, n, "X");
  require_finite(A, "A");
  require_finite(B, "B");
  require_finite(Q, "Q");
  require_finite(R, "R");
  require_finite(X, "X");
  const Matrix Nm = N.size() == 0 ? Matrix(Matrix::Zero(n, m)) : Matrix(N);
  require_shape(Nm, n, m, "N");
  require_finite(Nm, "N");
  Eigen::LLT<Matrix> llt(0.5 * (R + R.transpose()));
  if (llt.info() != Eigen::Success) throw InputError("R must be positive definite");
  CareTerms t;
  const Matrix RinvNt = llt.solve(Nm.transpose());
  t.Abar = A - B * RinvNt;
  t.Qbar = 0.5 * (Q + Q.transpose()) - Nm * RinvNt;
  t.G = B * llt.solve(B.transpose());
  return t;
}

}  // namespace

std::string to_string(GuardRailCode code) {
  switch (code) {
    case GuardRailCode::kNearlyUncontrollable: return "nearly_uncontrollable";
    case GuardRailCode::kRiccatiIllConditioned: return "riccati_ill_conditioned";
    case GuardRailCode::kTustinNearNyquist: return "tustin_near_nyquist";
    case GuardRailCode::kSampleTimeTooSlow: return "sample_time_too_slow";
    case GuardRailCode::kSaturationInLinearSpec: return "saturation_in_linear_spec";
  }
  return "unknown";
}

std::vector<GuardRailWarning> check_controllability(const Eigen::Ref<const Matrix>& A,
                                                    const Eigen::Ref<const Matrix>& B,
                                                    const GuardRailOptions& o) {
  const Index n = A.rows();
  require_shape(A, n, n, "A");
  require_shape(B, n, B.cols(), "B");
  require_finite(A, "A");
  require_finite(B, "B");
  std::vector<GuardRailWarning> w;
  if (n == 0) return w;
  const double na = spectral_norm(A), nb = spectral_norm(B);
  double ratio = 0.0;
  if (nb > 0.0) {
    const Matrix As = na > 0.0 ? Matrix(A / na) : Matrix(A);
    const Matrix C = lti::ctrb(As, B / nb);
    const Vector s = lti::numerical_rank(C).singular_values;
    ratio = s.size() >= n && s(0) > 0.0 ? s(n - 1) / s(0) : 0.0;
  }
  if (!(ratio >= o.min_controllability_ratio)) {
    w.push_back({GuardRailCode::kNearlyUncontrollable,
                 fmt::format("the plant is nearly uncontrollable: σ_min/σ_max of the controllability "
                             "matrix of (A/‖A‖, B/‖B‖) is {:.3g}, below {:.3g}; gains that move the "
                             "weakly reachable modes will be large and sensitive to model errors",
                             ratio, o.min_controllability_ratio),
                 ratio, o.min_controllability_ratio});
  }
  return w;
}

double riccati_condition_estimate(const Eigen::Ref<const Matrix>& A,
                                  const Eigen::Ref<const Matrix>& B,
                                  const Eigen::Ref<const Matrix>& Q,
                                  const Eigen::Ref<const Matrix>& R,
                                  const Eigen::Ref<const Matrix>& N,
                                  const Eigen::Ref<const Matrix>& X) {
  const CareTerms t = care_terms(A, B, Q, R, N, X);
  const Matrix Xs = 0.5 * (X + X.transpose());
  const double nx = spectral_norm(Xs);
  if (A.rows() == 0) return 0.0;
  if (!(nx > 0.0)) return std::numeric_limits<double>::infinity();
  const Matrix Acl = t.Abar - t.G * Xs;
  const double inv = inverse_lyapunov_operator_norm(Acl);
  if (!std::isfinite(inv)) return inv;
  return inv *
         (spectral_norm(t.Qbar) + 2.0 * spectral_norm(t.Abar) * nx + spectral_norm(t.G) * nx * nx) /
         nx;
}

std::vector<GuardRailWarning> check_riccati(const Eigen::Ref<const Matrix>& A,
                                            const Eigen::Ref<const Matrix>& B,
                                            const Eigen::Ref<const Matrix>& Q,
                                            const Eigen::Ref<const Matrix>& R,
                                            const Eigen::Ref<const Matrix>& N,
                                            const Eigen::Ref<const Matrix>& X,
                                            const GuardRailOptions& o) {
  const double kappa = riccati_condition_estimate(A, B, Q, R, N, X);  // validates the arguments
  std::vector<GuardRailWarning> w = check_riccati_residual(care_residual(A, B, Q, R, N, X), o);
  if (!(kappa <= o.max_riccati_condition)) {
    w.push_back({GuardRailCode::kRiccatiIllConditioned,
                 fmt::format("the Riccati equation is ill-conditioned: condition estimate {:.3g} "
                             "exceeds {:.3g}, so S and K may be accurate to only about {:.1g} "
                             "relative",
                             kappa, o.max_riccati_condition,
                             std::min(1.0, kappa * std::numeric_limits<double>::epsilon())),
                 kappa, o.max_riccati_condition});
  }
  return w;
}

std::vector<GuardRailWarning> check_tustin_sample_time(const ComplexVector& poles, double Ts_s,
                                                       const GuardRailOptions& o) {
  const double wmax = fastest_pole(poles, Ts_s, "Tustin check");
  const double fraction = wmax * Ts_s / std::numbers::pi;
  std::vector<GuardRailWarning> w;
  if (fraction > o.max_tustin_nyquist_fraction) {
    const double x = wmax * Ts_s / 2.0;
    const std::string warp =
        x < std::numbers::pi / 2.0
            ? fmt::format("Tustin's frequency warping there is {:.1f} %", 100.0 * (std::tan(x) / x - 1.0))
            : std::string("it lies beyond the Nyquist frequency");
    w.push_back({GuardRailCode::kTustinNearNyquist,
                 fmt::format("Tustin sample time {:.4g} s is close to the Nyquist limit of the "
                             "closed-loop poles: the fastest pole ({:.4g} rad/s) is at {:.3g} of "
                             "the Nyquist frequency {:.4g} rad/s (threshold {:.3g}); {}",
                             Ts_s, wmax, fraction, std::numbers::pi / Ts_s,
                             o.max_tustin_nyquist_fraction, warp),
                 fraction, o.max_tustin_nyquist_fraction});
  }
  return w;
}

std::vector<GuardRailWarning> check_controller_sample_time(const ComplexVector& poles, double Ts_s,
                                                           const GuardRailOptions& o) {
  const double wmax = fastest_pole(poles, Ts_s, "sample-time check");
  std::vector<GuardRailWarning> w;
  if (wmax == 0.0) return w;
  const double ratio = 2.0 * std::numbers::pi / Ts_s / wmax;
  if (ratio < o.min_sampling_ratio) {
    w.push_back({GuardRailCode::kSampleTimeTooSlow,
                 fmt::format("controller sample time {:.4g} s is too slow for the designed poles: "
                             "the sampling frequency {:.4g} rad/s is only {:.3g} times the fastest "
                             "pole's {:.4g} rad/s (at least {:.3g} expected)",
                             Ts_s, 2.0 * std::numbers::pi / Ts_s, ratio, wmax, o.min_sampling_ratio),
                 ratio, o.min_sampling_ratio});
  }
  return w;
}

std::vector<GuardRailWarning> check_riccati_residual(double res, const GuardRailOptions& o) {
  std::vector<GuardRailWarning> w;
  if (!(res <= o.max_riccati_residual)) {
    w.push_back({GuardRailCode::kRiccatiIllConditioned,
                 fmt::format("the Riccati solution is inaccurate: relative residual {:.3g} exceeds "
                             "{:.3g}",
                             res, o.max_riccati_residual),
                 res, o.max_riccati_residual});
  }
  return w;
}

std::vector<GuardRailWarning> check_saturation_in_linear_spec(double fraction, bool claims,
                                                              const std::string& claim,
                                                              const GuardRailOptions& o) {
  if (!(fraction >= 0.0 && fraction <= 1.0)) {
    throw InputError(fmt::format(
        "saturation check: the saturated fraction must be between 0 and 1 but is {}", fraction));
  }
  std::vector<GuardRailWarning> w;
  if (claims && fraction > o.max_saturated_fraction) {
    w.push_back({GuardRailCode::kSaturationInLinearSpec,
                 fmt::format("the actuators saturated in {:.3g} % of the control samples of a "
                             "scenario that claims {}: the loop left the linear regime the spec "
                             "was designed for, so the claim rests on a nonlinear response (limit "
                             "{:.3g} %)",
                             100.0 * fraction, claim, 100.0 * o.max_saturated_fraction),
                 fraction, o.max_saturated_fraction});
  }
  return w;
}

}  // namespace quadlab::design
