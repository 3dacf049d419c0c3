#include "quadlab/sim/hover_lqi_loop.h"

#include <fmt/format.h>

#include "quadlab/core/error.h"
#include "quadlab/design/lqr.h"
#include "quadlab/models/linearize.h"
#include "quadlab/sim/fast_math.h"
#include "quadlab/sim/hover_lqi_batch.h"

namespace quadlab::sim {
namespace {

using namespace models;  // NOLINT: state and input index names

constexpr int kLateral[10] = {kX, kY, kVx, kVy, kPhi, kTheta, kP, kQ, kXiX, kXiY};
constexpr int kAlt[3] = {kZ, kVz, kXiZ};
constexpr int kYaw[3] = {kPsi, kR, kXiPsi};

}  // namespace

void hover_lqi_augmented_model(const QuadrotorParams& P, Matrix& A_aug, Matrix& B_aug) {
  const Linearization lin = linearize_hover(P);
  A_aug = Matrix::Zero(kLoopStateSize, kLoopStateSize);
  B_aug = Matrix::Zero(kLoopStateSize, 4);
  A_aug.topLeftCorner(12, 12) = lin.A;
  B_aug.topRows(12) = lin.B;
  A_aug(kXiX, kX) = A_aug(kXiY, kY) = A_aug(kXiZ, kZ) = A_aug(kXiPsi, kPsi) = 1.0;
}

HoverLqiWorkload issue8_workload() {
  HoverLqiWorkload w;
  w.params = QuadrotorParams{};
  w.params.Iyy_kg_m2 = 0.01683;  // issue 8 uses Table 4.1's Ixx = Iyy
  Matrix A, B;
  hover_lqi_augmented_model(w.params, A, B);
  const auto res = design::lqr(A, B, Matrix::Identity(16, 16), Matrix::Identity(4, 4));
  w.K = res.K;
  return w;
}

HoverLqiSimulator::HoverLqiSimulator(const HoverLqiWorkload& workload) : workload_(workload) {
  workload_.params.validate();
  if (!(workload_.dt_s > 0.0) || !std::isfinite(workload_.dt_s)) {
    throw InputError(fmt::format("dt_s must be a positive finite number, got {}", workload_.dt_s));
  }
  if (!workload_.K.allFinite()) throw InputError("the gain K has non-finite entries");
  // Block structure: every entry outside the three channel blocks negligible.
  block_gain_ = detail::has_block_structure(workload_.K);
  for (int j = 0; j < 10; ++j) {
    K_lateral_(0, j) = workload_.K(kU2, kLateral[j]);
    K_lateral_(1, j) = workload_.K(kU3, kLateral[j]);
  }
  for (int j = 0; j < 3; ++j) {
    K_alt_[j] = workload_.K(kU1, kAlt[j]);
    K_yaw_[j] = workload_.K(kU4, kYaw[j]);
  }
}

LoopState HoverLqiSimulator::run(const LoopState& s0, long first_step, long steps) const {
  const QuadrotorParams& P = workload_.params;
  // Stage-by-stage RK4 (both kinematics). The batch kernel's restructured step
  // (src/sim/hover_lqi_batch.cc, detail::hover_lqi_run_single) was tried here: for one trajectory
  // it executes more instructions (≈1,370 vs ≈700 per step, callgrind) because its scalar code keeps
  // more values live; this loop stays the single-trajectory engine.
  const double h = workload_.dt_s;
  const double hh = 0.5 * h;
  const double hover = P.hover_thrust_N();
  // Rotations of the helix phase 0.1·t by half a step and a full step.
  double sh, ch, sf, cf;
  sincos_fast(0.1 * hh, sh, ch);
  sincos_fast(0.1 * h, sf, cf);

  LoopState s = s0;
  for (long k = first_step; k < first_step + steps; ++k) {
    const double t = static_cast<double>(k) * h;
    double s0r, c0r;
    sincos_fast(0.1 * t, s0r, c0r);
    // Reference at the three distinct stage times t, t + h/2, t + h.
    const double xr[3] = {s0r, s0r * ch + c0r * sh, s0r * cf + c0r * sf};
    const double yr[3] = {c0r, c0r * ch - s0r * sh, c0r * cf - s0r * sf};
    const double zr[3] = {-0.3 * t, -0.3 * (t + hh), -0.3 * (t + h)};

    // Control at t_k, held over the step.
    LoopState e = s;
    e[kX] -= xr[0];
    e[kY] -= yr[0];
    e[kZ] -= zr[0];
    e[kVx] -= 0.1 * c0r;
    e[kVy] += 0.1 * s0r;
    e[kVz] += 0.3;
    Input6 u;
    if (block_gain_) {
      Eigen::Matrix<double, 10, 1> el;
      for (int j = 0; j < 10; ++j) el[j] = e[kLateral[j]];
      const Eigen::Vector2d ul = K_lateral_ * el;
      u[kU1] = hover - (K_alt_[0] * e[kZ] + K_alt_[1] * e[kVz] + K_alt_[2] * e[kXiZ]);
      u[kU2] = -ul[0];
      u[kU3] = -ul[1];
      u[kU4] = -(K_yaw_[0] * e[kPsi] + K_yaw_[1] * e[kR] + K_yaw_[2] * e[kXiPsi]);
    } else {
      u = Input6(hover, 0, 0, 0) - workload_.K * e;
    }

    const auto f = [&](const LoopState& z, int stage) {
      AttitudeTrig<double> tr;
      sincos_fast(z[kPhi], tr.sphi, tr.cphi);
      sincos_fast(z[kTheta], tr.stheta, tr.ctheta);
      sincos_fast(z[kPsi], tr.spsi, tr.cpsi);
      LoopState dz;
      dz.head<12>() = quadrotor_derivative<double>(P, State6(z.head<12>()), u, tr);
      dz[kXiX] = z[kX] - xr[stage];
      dz[kXiY] = z[kY] - yr[stage];
      dz[kXiZ] = z[kZ] - zr[stage];
      dz[kXiPsi] = z[kPsi];
      return dz;
    };
    const LoopState k1 = f(s, 0);
    const LoopState k2 = f(LoopState(s + hh * k1), 1);
    const LoopState k3 = f(LoopState(s + hh * k2), 1);
    const LoopState k4 = f(LoopState(s + h * k3), 2);
    s += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return s;
}

}  // namespace quadlab::sim
