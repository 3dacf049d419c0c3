#include "quadlab/lti/response.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "quadlab/core/error.h"
#include "quadlab/lti/analysis.h"
#include "quadlab/lti/c2d.h"

namespace quadlab::lti {
namespace {

// Exact discretization of ẋ = Ax + Bu over one step h with the input held:
//   ZOH: x+ = Φ x + Γ1 u[k]
//   FOH: x+ = Φ x + (Γ1 − Γ2) u[k] + Γ2 u[k+1]     (Γ2 = (1/h)∫₀ʰ e^{A(h−τ)} B τ dτ)
struct StepMaps {
  Matrix Phi;  // nx × nx
  Matrix Bk;   // nx × nu, multiplies u[k]
  Matrix Bk1;  // nx × nu, multiplies u[k+1] (FOH only; empty for ZOH)
};

StepMaps discretize_step(const Matrix& A, const Matrix& B, double h, InputHold hold) {
  const auto nx = A.rows();
  const auto nu = B.cols();
  if (hold == InputHold::kZoh) {
    ZohMaps z = zoh_maps(A, B, h);
    return {std::move(z.Phi), std::move(z.Gamma), Matrix()};
  }
  const auto n = nx + 2 * nu;
  Matrix M = Matrix::Zero(n, n);
  M.topLeftCorner(nx, nx) = A * h;
  M.block(0, nx, nx, nu) = B * h;
  M.block(nx, nx + nu, nu, nu).setIdentity();
  const Matrix E = expm(M);
  const Matrix G1 = E.block(0, nx, nx, nu);
  const Matrix G2 = E.block(0, nx + nu, nx, nu);
  return {E.topLeftCorner(nx, nx), G1 - G2, G2};
}

// X.col(k+1) += Phi · X.col(k) for k = 0 … N−2 (the lsim inner loop: for 16 states, 256
// multiply-adds per sample). Eigen's matrix-vector kernel writing into the preallocated state
// history: no allocation per step. (A hand-written column loop measured 2.9× slower than this, and
// 1.6× slower even with an AVX2/FMA clone, on the project machine.)
// Fixed-size kernel: Phi zero-padded to P×P so that the compiler unrolls the product; the padded
// states stay exactly zero, so the result is the same as the dynamic-size recursion.
template <int P>
void recurse_fixed(const Matrix& Phi, Matrix& X) {
  const auto nx = Phi.rows();
  Eigen::Matrix<double, P, P> F = Eigen::Matrix<double, P, P>::Zero();
  F.topLeftCorner(nx, nx) = Phi;
  Eigen::Matrix<double, P, 1> x = Eigen::Matrix<double, P, 1>::Zero();
  x.head(nx) = X.col(0);
  for (Eigen::Index k = 0; k + 1 < X.cols(); ++k) {
    Eigen::Matrix<double, P, 1> next = F * x;
    next.head(nx) += X.col(k + 1);
    X.col(k + 1) = next.head(nx);
    x = next;
  }
}

void recurse(const Matrix& Phi, Matrix& X) {
  const auto nx = Phi.rows();
  if (nx <= 4) return recurse_fixed<4>(Phi, X);
  if (nx <= 8) return recurse_fixed<8>(Phi, X);
  if (nx <= 16) return recurse_fixed<16>(Phi, X);
  for (Eigen::Index k = 0; k + 1 < X.cols(); ++k) X.col(k + 1).noalias() += Phi * X.col(k);
}

// Steps equal within this relative tolerance share one discretization.
constexpr double kStepRelTol = 1e-9;

void check_grid(const Eigen::Ref<const Vector>& t) {
  if (t.size() == 0) throw InputError("the time grid is empty");
  require_finite(t, "t");
  for (Eigen::Index k = 1; k < t.size(); ++k) {
    if (!(t(k) > t(k - 1))) {
      throw InputError(fmt::format(
          "the time grid must be strictly increasing, but t[{}] = {} s follows t[{}] = {} s", k,
          t(k), k - 1, t(k - 1)));
    }
  }
}

void finish(const StateSpace& sys, const Eigen::Ref<const Matrix>& u, TimeResponse& r) {
  r.y.resize(sys.ny(), r.t.size());
  r.y.noalias() = sys.C() * r.x;
  r.y.noalias() += sys.D() * u;
  if (!r.x.allFinite() || !r.y.allFinite()) {
    throw NumericalError(
        "the simulated response overflowed (an unstable system over a long horizon?)");
  }
}

}  // namespace

TimeResponse lsim(const StateSpace& sys, const Eigen::Ref<const Matrix>& u,
                  const Eigen::Ref<const Vector>& t, const LsimOptions& options) {
  TimeResponse r;
  lsim(sys, u, t, options, r);
  return r;
}

void lsim(const StateSpace& sys, const Eigen::Ref<const Matrix>& u,
          const Eigen::Ref<const Vector>& t, const LsimOptions& options, TimeResponse& r) {
  check_grid(t);
  const auto N = t.size();
  const auto nx = sys.nx();
  const auto nu = sys.nu();
  if (u.rows() != nu || u.cols() != N) {
    throw InputError(fmt::format(
        "the input must be {}x{} (inputs x samples) but is {}x{}", nu, N, u.rows(), u.cols()));
  }
  require_finite(u, "u");
  if (options.x0.size() != 0 && options.x0.size() != nx) {
    throw InputError(
        fmt::format("x0 has {} entries but the system has {} states", options.x0.size(), nx));
  }
  require_finite(options.x0, "x0");

  r.t = t;
  r.x.resize(nx, N);
  if (options.x0.size() == nx && nx > 0) {
    r.x.col(0) = options.x0;
  } else {
    r.x.col(0).setZero();
  }
  if (nx == 0 || N == 1) {
    finish(sys, u, r);
    return;
  }

  if (sys.is_discrete()) {
    const double Ts = sys.Ts();
    for (Eigen::Index k = 1; k < N; ++k) {
      const double expected = t(0) + static_cast<double>(k) * Ts;
      if (std::abs(t(k) - expected) > 1e-9 * Ts + 1e-12 * std::abs(t(k))) {
        throw InputError(fmt::format(
            "a discrete system (Ts = {} s) must be simulated on t0 + k·Ts, but t[{}] = {} s", Ts,
            k, t(k)));
      }
    }
    // x[k+1] = A x[k] + B u[k]: the input terms for all k in one product, then the recursion.
    r.x.rightCols(N - 1).noalias() = sys.B() * u.leftCols(N - 1);
    const Matrix& A = sys.A();
    recurse(A, r.x);
    finish(sys, u, r);
    return;
  }

  // Continuous. Uniform grid (all steps within kStepRelTol of the mean): one discretization.
  const double h_mean = (t(N - 1) - t(0)) / static_cast<double>(N - 1);
  bool uniform = true;
  for (Eigen::Index k = 1; k < N && uniform; ++k) {
    uniform = std::abs((t(k) - t(k - 1)) - h_mean) <= kStepRelTol * h_mean;
  }
  const bool foh = options.hold == InputHold::kFoh;
  if (uniform) {
    const StepMaps m = discretize_step(sys.A(), sys.B(), h_mean, options.hold);
    r.x.rightCols(N - 1).noalias() = m.Bk * u.leftCols(N - 1);
    if (foh) r.x.rightCols(N - 1).noalias() += m.Bk1 * u.rightCols(N - 1);
    recurse(m.Phi, r.x);
    finish(sys, u, r);
    return;
  }

  // Nonuniform: one discretization per distinct step (steps within kStepRelTol share one).
  std::map<double, StepMaps> cache;
  for (Eigen::Index k = 0; k + 1 < N; ++k) {
    const double h = t(k + 1) - t(k);
    auto it = cache.lower_bound(h * (1.0 - kStepRelTol));
    if (it == cache.end() || it->first > h * (1.0 + kStepRelTol)) {
      it = cache.emplace(h, discretize_step(sys.A(), sys.B(), h, options.hold)).first;
    }
    const StepMaps& m = it->second;
    r.x.col(k + 1).noalias() = m.Phi * r.x.col(k);
    r.x.col(k + 1).noalias() += m.Bk * u.col(k);
    if (foh) r.x.col(k + 1).noalias() += m.Bk1 * u.col(k + 1);
  }
  finish(sys, u, r);
}

Vector time_grid(const StateSpace& sys, const TimeGridOptions& options) {
  const double tf_in = options.t_final_s;
  const double dt_in = options.dt_s;
  if (!std::isfinite(tf_in) || tf_in < 0.0) {
    throw InputError(fmt::format("the final time must be a positive number of seconds, got {}", tf_in));
  }
  if (!std::isfinite(dt_in) || dt_in < 0.0) {
    throw InputError(fmt::format("the time step must be a positive number of seconds, got {}", dt_in));
  }
  const bool discrete = sys.is_discrete();
  if (discrete && dt_in > 0.0 && std::abs(dt_in - sys.Ts()) > 1e-12 * sys.Ts()) {
    throw InputError(fmt::format(
        "the time step {} s differs from the sample time of the discrete system ({} s)", dt_in,
        sys.Ts()));
  }

  // Continuous-time decay rates and magnitudes of the poles (discrete: s = ln(z)/Ts).
  double slowest_decay = std::numeric_limits<double>::infinity();
  double fastest = 0.0;
  if (sys.nx() > 0) {
    const ComplexVector p = poles(sys);
    for (const Complex& z : p) {
      const Complex s = discrete ? (z == Complex(0, 0) ? Complex(-1e3 / sys.Ts(), 0)
                                                       : std::log(z) / sys.Ts())
                                 : z;
      fastest = std::max(fastest, std::abs(s));
      const double decay = -s.real();
      if (decay > 1e-9 * std::max(1.0, std::abs(s))) slowest_decay = std::min(slowest_decay, decay);
    }
  }
  double tf = tf_in;
  if (tf == 0.0) {
    tf = std::isfinite(slowest_decay) ? std::clamp(8.0 / slowest_decay, 1e-3, 1e4) : 10.0;
  }
  double dt = dt_in;
  if (discrete) {
    dt = sys.Ts();
  } else if (dt == 0.0) {
    dt = tf / 2000.0;
    if (fastest > 0.0) dt = std::min(dt, 0.2 * std::numbers::pi / fastest);
    dt = std::max(dt, tf / 1e6);
  }
  const double steps = discrete || dt_in > 0.0 ? std::floor(tf / dt + 1e-9) : std::ceil(tf / dt - 1e-9);
  if (steps > 1e7) {
    throw InputError(fmt::format(
        "the time grid would have {:.0f} samples (t_final {} s / dt {} s); at most 1e7", steps + 1,
        tf, dt));
  }
  const auto N = static_cast<Eigen::Index>(steps) + 1;
  Vector t(N);
  for (Eigen::Index k = 0; k < N; ++k) t(k) = static_cast<double>(k) * dt;
  return t;
}

namespace {
void check_input(const StateSpace& sys, Eigen::Index input) {
  if (input < 0 || input >= sys.nu()) {
    throw InputError(fmt::format("input {} does not exist (the system has {} input{}, numbered from 1)",
                                 input + 1, sys.nu(), sys.nu() == 1 ? "" : "s"));
  }
}
}  // namespace

TimeResponse step(const StateSpace& sys, Eigen::Index input, const Eigen::Ref<const Vector>& t) {
  check_input(sys, input);
  Matrix u = Matrix::Zero(sys.nu(), t.size());
  u.row(input).setOnes();
  return lsim(sys, u, t);
}

TimeResponse step(const StateSpace& sys, Eigen::Index input, const TimeGridOptions& grid) {
  check_input(sys, input);
  return step(sys, input, time_grid(sys, grid));
}

TimeResponse impulse(const StateSpace& sys, Eigen::Index input, const TimeGridOptions& grid) {
  check_input(sys, input);
  const Vector t = time_grid(sys, grid);
  Matrix u = Matrix::Zero(sys.nu(), t.size());
  if (sys.is_discrete()) {
    u(input, 0) = 1.0;
    return lsim(sys, u, t);
  }
  LsimOptions o;
  o.x0 = sys.B().col(input);
  return lsim(sys, u, t, o);
}

TimeResponse initial(const StateSpace& sys, const Eigen::Ref<const Vector>& x0,
                     const TimeGridOptions& grid) {
  if (x0.size() != sys.nx()) {
    throw InputError(fmt::format("x0 has {} entries but the system has {} states", x0.size(), sys.nx()));
  }
  const Vector t = time_grid(sys, grid);
  LsimOptions o;
  o.x0 = x0;
  return lsim(sys, Matrix::Zero(sys.nu(), t.size()), t, o);
}

}  // namespace quadlab::lti
