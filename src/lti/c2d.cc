#include "quadlab/lti/c2d.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>

#include "quadlab/core/error.h"

namespace quadlab::lti {
namespace {

// Higham 2005, Table 2.3: largest 1-norm for which the degree-m Padé approximant is accurate to
// unit roundoff (double precision).
constexpr double kTheta3 = 1.495585217958292e-2;
constexpr double kTheta5 = 2.539398330063230e-1;
constexpr double kTheta7 = 9.504178996162932e-1;
constexpr double kTheta9 = 2.097847961257068e0;
constexpr double kTheta13 = 5.371920351148152e0;

// Coefficients b_k of the numerator p_m(x) = Σ b_k x^k of the [m/m] Padé approximant of e^x.
constexpr std::array<double, 4> kB3 = {120., 60., 12., 1.};
constexpr std::array<double, 6> kB5 = {30240., 15120., 3360., 420., 30., 1.};
constexpr std::array<double, 8> kB7 = {17297280., 8648640., 1995840., 277200.,
                                       25200.,    1512.,    56.,      1.};
constexpr std::array<double, 10> kB9 = {17643225600., 8821612800., 2075673600., 302702400.,
                                        30270240.,    2162160.,    110880.,     3960.,
                                        90.,          1.};
constexpr std::array<double, 14> kB13 = {
    64764752532480000., 32382376266240000., 7771770303897600., 1187353796428800.,
    129060195264000.,   10559470521600.,    670442572800.,     33522128640.,
    1323241920.,        40840800.,          960960.,           16380.,
    182.,               1.};

// Odd part U and even part V of the degree-m Padé numerator for m ∈ {3, 5, 7, 9}, given powers
// A2 = A², A4, A6, A8 (those needed). p_m(A) = V + U, q_m(A) = V − U.
template <std::size_t N>
void pade_low(const Matrix& A, const std::array<const Matrix*, 4>& pw,
              const std::array<double, N>& b, Matrix& U, Matrix& V) {
  const auto n = A.rows();
  Matrix odd = b[1] * Matrix::Identity(n, n);
  V = b[0] * Matrix::Identity(n, n);
  for (std::size_t k = 2; k < N; k += 2) {
    const Matrix& P = *pw[k / 2 - 1];  // A^k
    V.noalias() += b[k] * P;
    odd.noalias() += b[k + 1] * P;
  }
  U.noalias() = A * odd;
}

}  // namespace

Matrix expm(const Eigen::Ref<const Matrix>& M) {
  if (M.rows() != M.cols()) {
    throw InputError(fmt::format("expm: the matrix must be square but is {}x{}", M.rows(), M.cols()));
  }
  require_finite(M, "expm argument");
  const auto n = M.rows();
  if (n == 0) return Matrix(0, 0);

  const double norm1 = M.cwiseAbs().colwise().sum().maxCoeff();
  Matrix A = M;
  Matrix U, V;
  int squarings = 0;

  const Matrix A2 = A * A;
  if (norm1 <= kTheta9) {
    Matrix A4, A6, A8;
    if (norm1 <= kTheta3) {
      pade_low(A, {&A2, nullptr, nullptr, nullptr}, kB3, U, V);
    } else {
      A4.noalias() = A2 * A2;
      if (norm1 <= kTheta5) {
        pade_low(A, {&A2, &A4, nullptr, nullptr}, kB5, U, V);
      } else {
        A6.noalias() = A4 * A2;
        if (norm1 <= kTheta7) {
          pade_low(A, {&A2, &A4, &A6, nullptr}, kB7, U, V);
        } else {
          A8.noalias() = A6 * A2;
          pade_low(A, {&A2, &A4, &A6, &A8}, kB9, U, V);
        }
      }
    }
  } else {
    // Degree 13 after scaling A by 2^-s so that ‖A/2^s‖₁ ≤ θ13.
    squarings = std::max(0, static_cast<int>(std::ceil(std::log2(norm1 / kTheta13))));
    const double scale = std::ldexp(1.0, -squarings);
    A *= scale;
    const Matrix S2 = A2 * (scale * scale);
    const Matrix S4 = S2 * S2;
    const Matrix S6 = S4 * S2;
    const auto& b = kB13;
    const Matrix I = Matrix::Identity(n, n);
    Matrix inner = b[13] * S6 + b[11] * S4 + b[9] * S2;
    Matrix odd = S6 * inner;
    odd.noalias() += b[7] * S6 + b[5] * S4 + b[3] * S2 + b[1] * I;
    U.noalias() = A * odd;
    inner = b[12] * S6 + b[10] * S4 + b[8] * S2;
    V.noalias() = S6 * inner;
    V.noalias() += b[6] * S6 + b[4] * S4 + b[2] * S2 + b[0] * I;
  }

  // r_m(A) = q_m(A)⁻¹ p_m(A) = (V − U)⁻¹ (V + U).
  Matrix R = (V - U).partialPivLu().solve(V + U);
  Matrix tmp(n, n);
  for (int i = 0; i < squarings; ++i) {
    tmp.noalias() = R * R;
    R.swap(tmp);
  }
  if (!R.allFinite()) {
    throw NumericalError(fmt::format(
        "expm: the exponential overflowed (1-norm of the argument {:g})", norm1));
  }
  return R;
}

ZohMaps zoh_maps(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B, double T) {
  if (A.rows() != A.cols() || B.rows() != A.rows()) {
    throw InputError(fmt::format("zoh_maps: A is {}x{} and B is {}x{}", A.rows(), A.cols(), B.rows(),
                                 B.cols()));
  }
  if (!std::isfinite(T) || T <= 0.0) {
    throw InputError(fmt::format("zoh_maps: the step must be a positive number of seconds, got {}", T));
  }
  require_finite(A, "A");
  require_finite(B, "B");
  const auto nx = A.rows();
  const auto nu = B.cols();
  const auto nc = nx + nu;
  if (nx == 0) return {Matrix(0, 0), Matrix(0, nu)};
  // The top block row W_k = [N1^k, N1^{k−1} N2] of M^k, M = [N1 N2; 0 0] = [A B; 0 0]·T; every
  // M^k (k ≥ 1) is [W_k; 0], and [a; 0]·[c; 0] = [a_left · c; 0].
  Matrix W1(nx, nc);
  W1.leftCols(nx) = A * T;
  W1.rightCols(nu) = B * T;
  // ‖M‖₁ = largest column sum of |W1| (the bottom rows are zero).
  const double norm1 = W1.cwiseAbs().colwise().sum().maxCoeff();
  int squarings = 0;
  int m;
  if (norm1 <= kTheta3) {
    m = 3;
  } else if (norm1 <= kTheta5) {
    m = 5;
  } else if (norm1 <= kTheta7) {
    m = 7;
  } else if (norm1 <= kTheta9) {
    m = 9;
  } else {
    m = 13;
    squarings = std::max(0, static_cast<int>(std::ceil(std::log2(norm1 / kTheta13))));
    W1 *= std::ldexp(1.0, -squarings);
  }
  const Matrix W2 = W1.leftCols(nx) * W1;
  Matrix W4, W6, W8;
  if (m >= 5) W4.noalias() = W2.leftCols(nx) * W2;
  if (m >= 7) W6.noalias() = W4.leftCols(nx) * W2;
  if (m >= 9 && m < 13) W8.noalias() = W4.leftCols(nx) * W4;
  // S = Σ b_{k+1} W_k and V = Σ b_k W_k over even k ≥ 2: the odd and even Padé sums without their
  // identity terms (b1·I and b0·I).
  Matrix S(nx, nc), V(nx, nc);
  auto sums = [&](const double* b, int deg) {
    S = b[3] * W2;
    V = b[2] * W2;
    if (deg >= 5) { S += b[5] * W4; V += b[4] * W4; }
    if (deg >= 7) { S += b[7] * W6; V += b[6] * W6; }
    if (deg >= 9) { S += b[9] * W8; V += b[8] * W8; }
  };
  const double* b = nullptr;
  switch (m) {
    case 3: b = kB3.data(); sums(b, 3); break;
    case 5: b = kB5.data(); sums(b, 5); break;
    case 7: b = kB7.data(); sums(b, 7); break;
    case 9: b = kB9.data(); sums(b, 9); break;
    default: {
      b = kB13.data();
      const Matrix X = b[13] * W6 + b[11] * W4 + b[9] * W2;
      const Matrix Y = b[12] * W6 + b[10] * W4 + b[8] * W2;
      S.noalias() = W6.leftCols(nx) * X;
      S += b[7] * W6 + b[5] * W4 + b[3] * W2;
      V.noalias() = W6.leftCols(nx) * Y;
      V += b[6] * W6 + b[4] * W4 + b[2] * W2;
    }
  }
  // Σ_odd = [b1·I + S_left, S_right; 0, b1·I];  U = M·Σ_odd has top row
  // [N1(b1·I + S_left), N1·S_right + b1·N2] and a zero bottom row.
  Matrix U(nx, nc);
  Matrix odd_left = S.leftCols(nx);
  odd_left.diagonal().array() += b[1];
  U.leftCols(nx).noalias() = W1.leftCols(nx) * odd_left;
  U.rightCols(nu).noalias() = W1.leftCols(nx) * S.rightCols(nu);
  U.rightCols(nu) += b[1] * W1.rightCols(nu);
  // Q = V − U = [b0·I + V_l − U_l, V_r − U_r; 0, b0·I], P = V + U likewise. Solving Q R = P:
  // R = [Q1⁻¹ P1, Q1⁻¹ (P2 − Q2); 0, I].
  Matrix Q1 = V.leftCols(nx) - U.leftCols(nx);
  Q1.diagonal().array() += b[0];
  Matrix rhs(nx, nc);
  rhs.leftCols(nx) = V.leftCols(nx) + U.leftCols(nx);
  rhs.leftCols(nx).diagonal().array() += b[0];
  rhs.rightCols(nu) = 2.0 * U.rightCols(nu);  // (V_r + U_r) − (V_r − U_r)
  Matrix R = Q1.partialPivLu().solve(rhs);
  // Squaring: [F G; 0 I]² = [F², F G + G; 0 I].
  Matrix tmp(nx, nc);
  for (int i = 0; i < squarings; ++i) {
    tmp.noalias() = R.leftCols(nx) * R;
    tmp.rightCols(nu) += R.rightCols(nu);
    R.swap(tmp);
  }
  if (!R.allFinite()) {
    throw NumericalError(fmt::format(
        "c2d zoh: the exponential overflowed (1-norm of [A B]·T is {:g})", norm1));
  }
  return {R.leftCols(nx), R.rightCols(nu)};
}

StateSpace c2d(const StateSpace& sys, double Ts, Discretization method, const C2dOptions& options) {
  if (!std::isfinite(Ts) || Ts <= 0.0) {
    throw InputError(fmt::format("c2d: the sample time Ts must be a positive number of seconds, got {}", Ts));
  }
  if (sys.is_discrete()) {
    throw InputError(fmt::format(
        "c2d: the system is already discrete (Ts = {} s); c2d needs a continuous system (Ts = 0)",
        sys.Ts()));
  }
  const auto nx = sys.nx();
  const auto nu = sys.nu();
  const Matrix& A = sys.A();
  const Matrix& B = sys.B();

  switch (method) {
    case Discretization::kZoh: {
      // Van Loan: e^{[A B; 0 0]T} = [Ad Bd; 0 I].
      ZohMaps z = zoh_maps(A, B, Ts);
      return StateSpace(std::move(z.Phi), std::move(z.Gamma), sys.C(), sys.D(), Ts);
    }
    case Discretization::kFoh: {
      // e^{[A B 0; 0 0 I; 0 0 0]T} = [Φ Γ1 Γ2; 0 I I; 0 0 I] with Γ1 = ∫₀ᵀe^{Aτ}dτ B,
      // Γ2 = ∫₀ᵀ e^{Aτ}(T − τ)/T dτ B (the I/T scaling of the ramp is folded in as in scipy).
      // Then Ad = Φ, Bd = Γ1 − Γ2 + Φ Γ2, Cd = C, Dd = D + C Γ2 (scipy cont2discrete 'foh').
      const auto n = nx + 2 * nu;
      Matrix M = Matrix::Zero(n, n);
      M.topLeftCorner(nx, nx) = A * Ts;
      M.block(0, nx, nx, nu) = B * Ts;
      M.block(nx, nx + nu, nu, nu).setIdentity();
      const Matrix E = expm(M);
      const Matrix Phi = E.topLeftCorner(nx, nx);
      const Matrix G1 = E.block(0, nx, nx, nu);
      const Matrix G2 = E.block(0, nx + nu, nx, nu);
      Matrix Bd = G1 - G2;
      Bd.noalias() += Phi * G2;
      Matrix Dd = sys.D();
      Dd.noalias() += sys.C() * G2;
      return StateSpace(Phi, std::move(Bd), sys.C(), std::move(Dd), Ts);
    }
    case Discretization::kTustin: {
      const double w = options.prewarp_rad_s;
      if (!std::isfinite(w) || w < 0.0) {
        throw InputError(fmt::format("c2d: the prewarp frequency must be ≥ 0 rad/s, got {}", w));
      }
      double T = Ts;  // effective T in the bilinear map s = (2/T)(z − 1)/(z + 1)
      if (w > 0.0) {
        if (w * Ts >= std::numbers::pi) {
          throw InputError(fmt::format(
              "c2d: the prewarp frequency {} rad/s must be below the Nyquist frequency π/Ts = {} rad/s",
              w, std::numbers::pi / Ts));
        }
        // s = (w / tan(wTs/2)) (z − 1)/(z + 1)  ⇔  T = 2 tan(wTs/2) / w.
        T = 2.0 * std::tan(w * Ts / 2.0) / w;
      }
      const Matrix I = Matrix::Identity(nx, nx);
      const Matrix ima = I - A * (T / 2.0);
      const auto lu = ima.fullPivLu();
      if (nx > 0 && !lu.isInvertible()) {
        throw NumericalError(fmt::format(
            "c2d tustin: I − A·T/2 is singular (A has an eigenvalue at 2/T = {} 1/s)", 2.0 / T));
      }
      Matrix Ad = lu.solve(I + A * (T / 2.0));
      Matrix Bd = lu.solve(B * T);
      // Cd = C (I − AT/2)⁻¹  ⇔  Cdᵀ = (I − AT/2)⁻ᵀ Cᵀ.
      Matrix Cd = ima.transpose().fullPivLu().solve(sys.C().transpose()).transpose();
      Matrix Dd = sys.D();
      Dd.noalias() += (sys.C() * Bd) * 0.5;
      if (!Ad.allFinite() || !Bd.allFinite() || !Cd.allFinite()) {
        throw NumericalError("c2d tustin: the solve with I − A·T/2 produced non-finite entries");
      }
      return StateSpace(std::move(Ad), std::move(Bd), std::move(Cd), std::move(Dd), Ts);
    }
  }
  throw InputError("c2d: unknown discretization method");
}

Discretization parse_discretization(const std::string& name) {
  if (name == "zoh") return Discretization::kZoh;
  if (name == "tustin" || name == "bilinear") return Discretization::kTustin;
  if (name == "foh") return Discretization::kFoh;
  throw InputError(fmt::format("--method: unknown discretization method '{}' (use zoh, tustin or foh)", name));
}

const char* to_string(Discretization method) {
  switch (method) {
    case Discretization::kZoh: return "zoh";
    case Discretization::kTustin: return "tustin";
    case Discretization::kFoh: return "foh";
  }
  return "?";
}

}  // namespace quadlab::lti
