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

// The 4-lane helpers below take and return 32-byte vectors; they have internal linkage and are
// always inlined, so the baseline-vs-AVX calling-convention note (-Wpsabi) does not concern them.
#pragma GCC diagnostic ignored "-Wpsabi"
typedef double v4d __attribute__((vector_size(32)));
typedef long long v4i __attribute__((vector_size(32)));

// Lane permutations (GCC vector shuffles: vpermpd / vunpck / vperm2f128 with AVX2).
QUADLAB_ALWAYS_INLINE v4d lane(const v4d& v, int l) { return __builtin_shuffle(v, v4i{l, l, l, l}); }

// Per-run constants of the restructured step. The state is held in five 4-lane vectors
//   X = [x y z 0], V = [vx vy vz 0], E = [φ θ ψ 0], W = [p q r 0], Xi = [ξx ξy ξz ξψ];
// the input scaled and in the lane order M = [U2/Ixx U3/Iyy U4/Izz U1/m] (the moments line up with
// p q r; the last lane is the thrust per mass).
struct StepConstants {
  double h, hh, h6, h3, hsq6, hsq2, hqq, hcube12;  // h, h/2, h/6, h/3, h²/6, h²/2, h²/4, h³/12
  double grav;
  double sh, ch, sf, cf;  // sin/cos of the helix phase advance over h/2 and h
  v4d gyro_d, gyro_e;     // Ẇ = M − [q p p]·([r r q]·gyro_d + gyro_e), see gyro
  v4d mbar;               // M of ū = [m g 0 0 0] plus the reference's constant term K̃_vz·(−0.3)
  v4d Kcol[16];           // −∂M/∂s: columns of K scaled like M, for X, V, E, W (3 lanes) and Xi (4)
};

// The rate-coupling part of eq. 2.33 for rates w = [p q r 0], so that Ẇ = M − gyro(w):
//   ṗ = U2/Ixx − q (r (Izz − Iyy) + Jr Ω)/Ixx,  q̇ = U3/Iyy − p (r (Ixx − Izz) − Jr Ω)/Iyy,
//   ṙ = U4/Izz − p (q (Iyy − Ixx))/Izz.
QUADLAB_ALWAYS_INLINE v4d gyro(const StepConstants& c, const v4d& w) {
  const v4d a = __builtin_shuffle(w, v4i{1, 0, 0, 3});
  const v4d b = __builtin_shuffle(w, v4i{2, 2, 1, 3});
  return a * (b * c.gyro_d + c.gyro_e);
}

// One RK4 step of the small-angle loop at step index k, restructured (hover_lqi_loop.h):
//   rotational stages j = 1..4 (held input):   W_1 = W,  W_j = W + c_j Ẇ_{j−1},  Ẇ_j = M − gyro(W_j)
//                                               E_1 = E,  E_j = E + c_j W_{j−1}
//   accelerations a_j = f_acc(E_j, U1): the 12 sin/cos as [φ₁..φ₄], [θ₁..θ₄], [ψ₁..ψ₄]
//   RK4 of ẋ = v, v̇ = a_j, ξ̇ = x − x_r(t_j) in closed form:
//     x' = x + h v + h²/6 (a₁ + a₂ + a₃),  v' = v + h/6 (a₁ + 2a₂ + 2a₃ + a₄),
//     ξ' = ξ + h x + h²/2 v + h³/12 (a₁ + a₂) − h/6 (x_r(t) + 4 x_r(t + h/2) + x_r(t + h)),
// the last from the stage positions x, x + h/2 v, x + h/2 (v + h/2 a₁), x + h (v + h/2 a₂). The same
// RK4 step as the plain reference's, re-associated so that the dependency chains that run from
// one step's control to the next (through the rates, and through the angles, their sin/cos and the
// accelerations) are short; rounding differences only.
QUADLAB_ALWAYS_INLINE void small_angle_step(const StepConstants& c, v4d& X, v4d& V, v4d& E, v4d& W, v4d& Xi,
                                            long k) {
  const v4d zero = {};
  const v4d* K = c.Kcol;
  // Reference at t, t + h/2, t + h, and its part of the control (off the state's chains).
  const double t = static_cast<double>(k) * c.h;
  double s0r, c0r;
  sincos_fast(0.1 * t, s0r, c0r);
  const double xrh = s0r * c.ch + c0r * c.sh, xrf = s0r * c.cf + c0r * c.sf;
  const double yrh = c0r * c.ch - s0r * c.sh, yrf = c0r * c.cf - s0r * c.sf;
  const double zr0 = -0.3 * t, zrh = -0.3 * (t + c.hh), zrf = -0.3 * (t + c.h);
  const v4d ref_sum = {(s0r + xrf) + 4.0 * xrh, (c0r + yrf) + 4.0 * yrh, (zr0 + zrf) + 4.0 * zrh, 0.0};
  const v4d mref = c.mbar + (((K[0] * s0r + K[1] * c0r) + K[2] * zr0) + (K[3] * (0.1 * c0r) + K[4] * (-0.1 * s0r)));

  // Sampled control M = M̄ − K̃ (s − s_ref), column by column; the groups that arrive last in the
  // step's dependency chains (X, V, Xi) are summed last.
  const v4d pe = (K[6] * lane(E, 0) + K[7] * lane(E, 1)) + K[8] * lane(E, 2);
  const v4d pw = (K[9] * lane(W, 0) + K[10] * lane(W, 1)) + K[11] * lane(W, 2);
  const v4d px = (K[0] * lane(X, 0) + K[1] * lane(X, 1)) + K[2] * lane(X, 2);
  const v4d pv = (K[3] * lane(V, 0) + K[4] * lane(V, 1)) + K[5] * lane(V, 2);
  const v4d pxi = (K[12] * lane(Xi, 0) + K[13] * lane(Xi, 1)) + (K[14] * lane(Xi, 2) + K[15] * lane(Xi, 3));
  const v4d m = ((mref - (pe + pw)) - pxi) - (px + pv);
  const v4d mr = __builtin_shuffle(m, zero, v4i{0, 1, 2, 7});  // [U2/Ixx U3/Iyy U4/Izz 0]
  const v4d ntpm = -lane(m, 3);                               // −U1/m

  // Rotational stages (W_j, E_j of the comment above, with W_2, E_3, E_4 re-associated so that
  // they follow M and Ẇ_2 by one multiply-add).
  const v4d g1 = gyro(c, W);
  const v4d D1 = mr - g1;
  const v4d W2 = (W - c.hh * g1) + c.hh * mr;
  const v4d E2 = E + c.hh * W;
  const v4d E3 = (E2 - c.hqq * g1) + c.hqq * mr;
  const v4d D2 = mr - gyro(c, W2);
  const v4d W3 = W + c.hh * D2;
  const v4d E4 = (E + c.h * W) + c.hsq2 * D2;
  const v4d D3 = mr - gyro(c, W3);
  const v4d W4 = W + c.h * D3;
  const v4d D4 = mr - gyro(c, W4);

  // Stage angles transposed to one stage per lane, their sin/cos, the accelerations.
  const v4d t12lo = __builtin_shuffle(E, E2, v4i{0, 4, 2, 6});  // φ1 φ2 ψ1 ψ2
  const v4d t12hi = __builtin_shuffle(E, E2, v4i{1, 5, 3, 7});  // θ1 θ2 0 0
  const v4d t34lo = __builtin_shuffle(E3, E4, v4i{0, 4, 2, 6});
  const v4d t34hi = __builtin_shuffle(E3, E4, v4i{1, 5, 3, 7});
  v4d sphi, cphi, sth, cth, spsi, cpsi;
  sincos_fast_lanes(__builtin_shuffle(t12lo, t34lo, v4i{0, 1, 4, 5}), sphi, cphi);
  sincos_fast_lanes(__builtin_shuffle(t12hi, t34hi, v4i{0, 1, 4, 5}), sth, cth);
  sincos_fast_lanes(__builtin_shuffle(t12lo, t34lo, v4i{2, 3, 6, 7}), spsi, cpsi);
  const v4d cphi_sth = cphi * sth;
  const v4d ax = (cphi_sth * cpsi + sphi * spsi) * ntpm;
  const v4d ay = (cphi_sth * spsi - sphi * cpsi) * ntpm;
  const v4d az = c.grav + (cphi * cth) * ntpm;
  // Back to one vector per stage: A_j = [ax ay az 0] of stage j.
  const v4d u0 = __builtin_shuffle(ax, ay, v4i{0, 4, 2, 6});  // ax1 ay1 ax3 ay3
  const v4d u1 = __builtin_shuffle(ax, ay, v4i{1, 5, 3, 7});  // ax2 ay2 ax4 ay4
  const v4d u2 = __builtin_shuffle(az, zero, v4i{0, 4, 2, 6});
  const v4d u3 = __builtin_shuffle(az, zero, v4i{1, 5, 3, 7});
  const v4d A1 = __builtin_shuffle(u0, u2, v4i{0, 1, 4, 5});
  const v4d A2 = __builtin_shuffle(u1, u3, v4i{0, 1, 4, 5});
  const v4d A3 = __builtin_shuffle(u0, u2, v4i{2, 3, 6, 7});
  const v4d A4 = __builtin_shuffle(u1, u3, v4i{2, 3, 6, 7});

  // RK4 update. Lane 3 of Xi is ξψ, whose stage derivatives are the stage yaw angles.
  const v4d esum = (E + 2.0 * E2) + (2.0 * E3 + E4);  // lane 2: ψ₁ + 2ψ₂ + 2ψ₃ + ψ₄
  const v4d xi_ref = __builtin_shuffle(ref_sum, -esum, v4i{0, 1, 2, 6});
  const v4d a12 = A1 + A2;
  Xi = ((Xi + (c.h * X + c.hsq2 * V)) - c.h6 * xi_ref) + c.hcube12 * a12;
  X = (X + c.h * V) + c.hsq6 * (a12 + A3);
  V = (V + c.h6 * (A1 + A4)) + c.h3 * (A2 + A3);
  E = E + c.h6 * ((W + 2.0 * W2) + (2.0 * W3 + W4));
  W = (W + c.h6 * ((D1 + 2.0 * D2) + 2.0 * D3)) + c.h6 * D4;
}

QUADLAB_ALWAYS_INLINE LoopState run_small_angle(const StepConstants& constants, const LoopState& s0,
                                                long first_step, long steps) {
  const StepConstants c = constants;
  v4d X = {s0[kX], s0[kY], s0[kZ], 0.0};
  v4d V = {s0[kVx], s0[kVy], s0[kVz], 0.0};
  v4d E = {s0[kPhi], s0[kTheta], s0[kPsi], 0.0};
  v4d W = {s0[kP], s0[kQ], s0[kR], 0.0};
  v4d Xi = {s0[kXiX], s0[kXiY], s0[kXiZ], s0[kXiPsi]};
  for (long k = first_step; k < first_step + steps; ++k) small_angle_step(c, X, V, E, W, Xi, k);
  LoopState out;
  for (int a = 0; a < 3; ++a) {
    out[kX + a] = X[a];
    out[kVx + a] = V[a];
    out[kPhi + a] = E[a];
    out[kP + a] = W[a];
  }
  for (int a = 0; a < 4; ++a) out[kXiX + a] = Xi[a];
  return out;
}

// The loop compiled twice: for the x86-64 baseline (SSE2: each 4-lane vector is two registers) and,
// chosen at run time, for AVX2 (one register, three-operand instructions). No FMA in either (the
// project builds without -march; a build with -mfma could contract multiply-adds differently on the
// two paths), so both round identically (tested).
LoopState run_small_angle_baseline(const StepConstants& c, const LoopState& s0, long first_step, long steps) {
  return run_small_angle(c, s0, first_step, steps);
}

#if defined(__x86_64__) || defined(__i386__)
#define QUADLAB_SIM_AVX2_PATH 1
__attribute__((target("avx2"))) LoopState run_small_angle_avx2(const StepConstants& c, const LoopState& s0,
                                                               long first_step, long steps) {
  return run_small_angle(c, s0, first_step, steps);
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
  c.h3 = 2.0 * c.h6;  // exactly twice h/6
  c.hsq6 = h * h / 6.0;
  c.hsq2 = 0.5 * h * h;
  c.hqq = 0.25 * h * h;
  c.hcube12 = h * h * h / 12.0;
  c.grav = P.gravity_m_s2;
  sincos_fast(0.1 * c.hh, c.sh, c.ch);
  sincos_fast(0.1 * h, c.sf, c.cf);
  const double jr_omega = P.rotor_inertia_kg_m2 * P.gyro_rotor_speed_rad_s;
  const double ix = 1.0 / P.Ixx_kg_m2, iy = 1.0 / P.Iyy_kg_m2, iz = 1.0 / P.Izz_kg_m2, im = 1.0 / P.mass_kg;
  c.gyro_d = v4d{(P.Izz_kg_m2 - P.Iyy_kg_m2) * ix, (P.Ixx_kg_m2 - P.Izz_kg_m2) * iy,
                 (P.Iyy_kg_m2 - P.Ixx_kg_m2) * iz, 0.0};
  c.gyro_e = v4d{jr_omega * ix, -jr_omega * iy, 0.0, 0.0};
  constexpr int kColumn[16] = {kX, kY, kZ, kVx, kVy, kVz, kPhi, kTheta, kPsi, kP, kQ, kR, kXiX, kXiY, kXiZ, kXiPsi};
  for (int j = 0; j < 16; ++j) {
    const int col = kColumn[j];
    c.Kcol[j] = v4d{w.K(kU2, col) * ix, w.K(kU3, col) * iy, w.K(kU4, col) * iz, w.K(kU1, col) * im};
  }
  c.mbar = v4d{0.0, 0.0, 0.0, P.hover_thrust_N() * im} + c.Kcol[5] * -0.3;  // s_ref's vz = −0.3
  return c;
}

}  // namespace

LoopState HoverLqiSimulator::run(const LoopState& s0, long first_step, long steps) const {
  if (!uses_restructured_step()) return run_stagewise(s0, first_step, steps);
#ifdef QUADLAB_SIM_AVX2_PATH
  if (cpu_has_avx2()) return run_small_angle_avx2(step_constants(workload_), s0, first_step, steps);
#endif
  return run_small_angle_baseline(step_constants(workload_), s0, first_step, steps);
}

LoopState HoverLqiSimulator::run_baseline_isa(const LoopState& s0, long first_step, long steps) const {
  if (!uses_restructured_step()) return run_stagewise(s0, first_step, steps);
  return run_small_angle_baseline(step_constants(workload_), s0, first_step, steps);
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
