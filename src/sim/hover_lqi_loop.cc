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

namespace {

typedef double v4d __attribute__((vector_size(32)));

// Per-run constants of the restructured step, copied into the loop's frame so that the state
// stores cannot alias them.
struct StepConstants {
  double h, hh, h6, hsq6, hsq2, hcube12;  // h, h/2, h/6, h²/6, h²/2, h³/12
  double hover, mass, grav;
  double jr_omega, dzy, dxz, dyx, inv_ixx, inv_iyy, inv_izz;
  double sh, ch, sf, cf;  // sin/cos of the helix phase advance over h/2 and h
  double K[4][kLoopStateSize];
};

// u_k = ū − K (s_k − s_ref(t_k)) with the velocity and position terms, which arrive last in the
// step's dependency chain, added last.
template <bool kBlockGain>
QUADLAB_ALWAYS_INLINE void sampled_control(const StepConstants& c, const double* e, double u[4]) {
  if constexpr (kBlockGain) {
    const double* k1 = c.K[kU1];
    u[kU1] = c.hover - ((k1[kXiZ] * e[kXiZ] + k1[kZ] * e[kZ]) + k1[kVz] * e[kVz]);
    for (int i = kU2; i <= kU3; ++i) {
      const double* ki = c.K[i];
      const double early = (ki[kPhi] * e[kPhi] + ki[kTheta] * e[kTheta]) + (ki[kXiX] * e[kXiX] + ki[kXiY] * e[kXiY]);
      const double late = ((ki[kX] * e[kX] + ki[kY] * e[kY]) + (ki[kP] * e[kP] + ki[kQ] * e[kQ])) +
                          (ki[kVx] * e[kVx] + ki[kVy] * e[kVy]);
      u[i] = -(early + late);
    }
    const double* k4 = c.K[kU4];
    u[kU4] = -((k4[kPsi] * e[kPsi] + k4[kXiPsi] * e[kXiPsi]) + k4[kR] * e[kR]);
  } else {
    for (int i = 0; i < 4; ++i) {
      const double* ki = c.K[i];
      double t[kLoopStateSize];
      for (int j = 0; j < kLoopStateSize; ++j) t[j] = ki[j] * e[j];
      for (int w = 1; w < kLoopStateSize; w *= 2)
        for (int j = 0; j + w < kLoopStateSize; j += 2 * w) t[j] += t[j + w];
      u[i] = -t[0];
    }
    u[kU1] += c.hover;
  }
}

// One RK4 step of the small-angle loop at step index k, restructured (hover_lqi_loop.h):
//   rotational stages j = 1..4 (held input):   ω_1 = ω,  ω_j = ω + c_j ω̇_{j−1},  ω̇_j = f_rot(ω_j, u)
//                                               η_1 = η,  η_j = η + c_j ω_{j−1}       (η = φ θ ψ)
//   accelerations a_j = f_acc(η_j, U1)  (the 12 sin/cos: stages 1, 2 and 3, 4 in SSE2 lanes)
//   RK4 of ẋ = v, v̇ = a_j, ξ̇ = x − x_r(t_j) in closed form:
//     x' = x + h v + h²/6 (a₁ + a₂ + a₃),  v' = v + h/6 (a₁ + 2a₂ + 2a₃ + a₄),
//     ξ' = ξ + h x + h²/2 v + h³/12 (a₁ + a₂) − h/6 (x_r(t) + 4 x_r(t + h/2) + x_r(t + h)),
// the last from the stage positions x, x + h/2 v, x + h/2 (v + h/2 a₁), x + h (v + h/2 a₂). The same
// RK4 step as the plain reference's, re-associated (rounding differences only).
template <bool kBlockGain>
QUADLAB_ALWAYS_INLINE void small_angle_step(const StepConstants& c, double* s, long k) {
  // Reference at t, t + h/2, t + h (off the state's dependency chain).
  const double t = static_cast<double>(k) * c.h;
  double s0r, c0r;
  sincos_fast(0.1 * t, s0r, c0r);
  const double ref[3][3] = {{s0r, s0r * c.ch + c0r * c.sh, s0r * c.cf + c0r * c.sf},
                            {c0r, c0r * c.ch - s0r * c.sh, c0r * c.cf - s0r * c.sf},
                            {-0.3 * t, -0.3 * (t + c.hh), -0.3 * (t + c.h)}};

  double e[kLoopStateSize];
  for (int i = 0; i < kLoopStateSize; ++i) e[i] = s[i];
  e[kX] -= ref[0][0];
  e[kY] -= ref[1][0];
  e[kZ] -= ref[2][0];
  e[kVx] -= 0.1 * c0r;
  e[kVy] += 0.1 * s0r;
  e[kVz] += 0.3;
  double u[4];
  sampled_control<kBlockGain>(c, e, u);

  // Rotational stages: rate[j][a] = ω_j, drate[j][a] = ω̇_j, ang[j][a] = η_j (a = x, y, z axis).
  double rate[4][3], drate[4][3], ang[4][3];
  const double cst[4] = {0.0, c.hh, c.hh, c.h};
#pragma GCC unroll 4
  for (int j = 0; j < 4; ++j) {
#pragma GCC unroll 3
    for (int a = 0; a < 3; ++a) {
      if (j == 0) {
        rate[0][a] = s[kP + a];
        ang[0][a] = s[kPhi + a];
      } else {
        rate[j][a] = s[kP + a] + cst[j] * drate[j - 1][a];
        ang[j][a] = s[kPhi + a] + cst[j] * rate[j - 1][a];
      }
    }
    const double p = rate[j][0], q = rate[j][1], r = rate[j][2];
    drate[j][0] = (u[kU2] - q * (r * c.dzy + c.jr_omega)) * c.inv_ixx;
    drate[j][1] = (u[kU3] + p * (c.jr_omega - r * c.dxz)) * c.inv_iyy;
    drate[j][2] = (u[kU4] - (p * q) * c.dyx) * c.inv_izz;
  }

  // Accelerations of the four stages, one stage per lane.
  const double tpm = u[kU1] / c.mass;
  v4d sn[3], cs[3];
#pragma GCC unroll 3
  for (int a = 0; a < 3; ++a) sincos_fast_lanes(v4d{ang[0][a], ang[1][a], ang[2][a], ang[3][a]}, sn[a], cs[a]);
  const v4d cphi_sth = cs[0] * sn[1];
  const v4d acc[3] = {-(cphi_sth * cs[2] + sn[0] * sn[2]) * tpm, -(cphi_sth * sn[2] - sn[0] * cs[2]) * tpm,
                      c.grav - (cs[0] * cs[1]) * tpm};

#pragma GCC unroll 3
  for (int a = 0; a < 3; ++a) {
    const v4d A = acc[a];
    const double x = s[kX + a], v = s[kVx + a];
    const double a12 = A[0] + A[1];
    s[kX + a] = x + (c.h * v + c.hsq6 * (a12 + A[2]));
    s[kVx + a] = v + c.h6 * ((A[0] + 2.0 * A[1]) + (2.0 * A[2] + A[3]));
    const double rsum = (ref[a][0] + ref[a][2]) + 4.0 * ref[a][1];
    s[kXiX + a] = s[kXiX + a] + ((c.h * x + (c.hsq2 * v + c.hcube12 * a12)) - c.h6 * rsum);
    s[kPhi + a] = s[kPhi + a] + c.h6 * ((rate[0][a] + 2.0 * rate[1][a]) + (2.0 * rate[2][a] + rate[3][a]));
    s[kP + a] = s[kP + a] + c.h6 * (((drate[0][a] + 2.0 * drate[1][a]) + 2.0 * drate[2][a]) + drate[3][a]);
  }
  s[kXiPsi] = s[kXiPsi] + c.h6 * ((ang[0][2] + 2.0 * ang[1][2]) + (2.0 * ang[2][2] + ang[3][2]));
}

template <bool kBlockGain>
QUADLAB_ALWAYS_INLINE LoopState run_small_angle(const StepConstants& constants, const LoopState& s0,
                                                long first_step, long steps) {
  const StepConstants c = constants;
  double s[kLoopStateSize];
  for (int i = 0; i < kLoopStateSize; ++i) s[i] = s0[i];
  for (long k = first_step; k < first_step + steps; ++k) small_angle_step<kBlockGain>(c, s, k);
  LoopState out;
  for (int i = 0; i < kLoopStateSize; ++i) out[i] = s[i];
  return out;
}

// The loop compiled twice: for the x86-64 baseline (SSE2: each 4-lane vector is two registers) and,
// chosen at run time, for AVX2 (one register, three-operand instructions). No FMA in either, so
// both round identically (tested).
LoopState run_small_angle_baseline(const StepConstants& c, bool block_gain, const LoopState& s0,
                                   long first_step, long steps) {
  return block_gain ? run_small_angle<true>(c, s0, first_step, steps)
                    : run_small_angle<false>(c, s0, first_step, steps);
}

#if defined(__x86_64__) || defined(__i386__)
#define QUADLAB_SIM_AVX2_PATH 1
__attribute__((target("avx2"))) LoopState run_small_angle_avx2(const StepConstants& c, bool block_gain,
                                                               const LoopState& s0, long first_step, long steps) {
  return block_gain ? run_small_angle<true>(c, s0, first_step, steps)
                    : run_small_angle<false>(c, s0, first_step, steps);
}

bool cpu_has_avx2() {
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return yes;
}
#endif

}  // namespace

namespace {

StepConstants step_constants(const HoverLqiWorkload& w) {
  const QuadrotorParams& P = w.params;
  StepConstants c{};
  const double h = w.dt_s;
  c.h = h;
  c.hh = 0.5 * h;
  c.h6 = h / 6.0;
  c.hsq6 = h * h / 6.0;
  c.hsq2 = 0.5 * h * h;
  c.hcube12 = h * h * h / 12.0;
  c.hover = P.hover_thrust_N();
  c.mass = P.mass_kg;
  c.grav = P.gravity_m_s2;
  c.jr_omega = P.rotor_inertia_kg_m2 * P.gyro_rotor_speed_rad_s;
  c.dzy = P.Izz_kg_m2 - P.Iyy_kg_m2;
  c.dxz = P.Ixx_kg_m2 - P.Izz_kg_m2;
  c.dyx = P.Iyy_kg_m2 - P.Ixx_kg_m2;
  c.inv_ixx = 1.0 / P.Ixx_kg_m2;
  c.inv_iyy = 1.0 / P.Iyy_kg_m2;
  c.inv_izz = 1.0 / P.Izz_kg_m2;
  sincos_fast(0.1 * c.hh, c.sh, c.ch);
  sincos_fast(0.1 * h, c.sf, c.cf);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < kLoopStateSize; ++j) c.K[i][j] = w.K(i, j);
  return c;
}

}  // namespace

LoopState HoverLqiSimulator::run(const LoopState& s0, long first_step, long steps) const {
  if (!uses_restructured_step()) return run_stagewise(s0, first_step, steps);
#ifdef QUADLAB_SIM_AVX2_PATH
  if (cpu_has_avx2()) return run_small_angle_avx2(step_constants(workload_), block_gain_, s0, first_step, steps);
#endif
  return run_small_angle_baseline(step_constants(workload_), block_gain_, s0, first_step, steps);
}

LoopState HoverLqiSimulator::run_baseline_isa(const LoopState& s0, long first_step, long steps) const {
  if (!uses_restructured_step()) return run_stagewise(s0, first_step, steps);
  return run_small_angle_baseline(step_constants(workload_), block_gain_, s0, first_step, steps);
}

const char* HoverLqiSimulator::isa() {
#ifdef QUADLAB_SIM_AVX2_PATH
  if (cpu_has_avx2()) return "avx2";
#endif
  return "sse2";
}

LoopState HoverLqiSimulator::run_stagewise(const LoopState& s0, long first_step, long steps) const {
  const QuadrotorParams& P = workload_.params;
  // Stage-by-stage RK4 (both kinematics): each stage's sin/cos waits for the previous stage.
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
