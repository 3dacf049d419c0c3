// The closed-loop kernel shared by the single-trajectory engine (HoverLqiSimulator, small-angle
// kinematics) and the batch engine (sim/hover_lqi_batch.h).
//
// RK4 restructured for the small-angle model with the input held over the step: the rotational
// subsystem (φ θ ψ p q r) does not depend on position or velocity, and the accelerations depend
// only on the attitude and the held thrust. So one step is
//   1. the sampled control u_k (block-sparse or dense K, pairwise sums);
//   2. the four RK4 stages of the rotational subsystem (a short scalar chain);
//   3. the sines and cosines of the twelve stage angles (φ, θ, ψ at four stages), all independent,
//      evaluated in SIMD lanes;
//   4. the translational stages in closed form: with ẋ = v, v̇ = a_j at stage j (a_j from step 3),
//      RK4 gives exactly  x' = x + h v + h²/6 (a₁ + a₂ + a₃),  v' = v + h/6 (a₁ + 2a₂ + 2a₃ + a₄),
//      and the integrators' stage derivatives x_j − x_r(t_j) from the stage positions
//      x, x + h/2 v, x + h/2 (v + h/2 a₁), x + h (v + h/2 a₂).
// This is the same RK4 step as the plain reference (sim/hover_lqi_reference.h), re-associated: the
// results differ from it by rounding only (test: 1e-9 after 20,000 steps).
//
// The batch runs the same arithmetic on GCC vector types, one trajectory per lane, compiled three
// times (SSE2, AVX2, AVX-512F) and chosen at run time. Floating-point contraction is switched off
// for this file so that the AVX-512 code (whose instruction set has FMA) rounds exactly like the
// SSE2 code and like the scalar single-trajectory engine: results do not depend on the CPU.
#include "quadlab/sim/hover_lqi_batch.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "quadlab/core/error.h"

#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")

#include "quadlab/sim/fast_math.h"  // after the pragma: sincos_fast inlined here without contraction

namespace quadlab::sim {
namespace {

using namespace models;  // NOLINT: state and input index names

typedef double v2d __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
typedef double v8d __attribute__((vector_size(64)));

constexpr int kLateral[10] = {kX, kY, kVx, kVy, kPhi, kTheta, kP, kQ, kXiX, kXiY};
constexpr int kAlt[3] = {kZ, kVz, kXiZ};
constexpr int kYaw[3] = {kPsi, kR, kXiPsi};

// sin and cos of every lane of x with exactly the IEEE operations of sincos_fast (fast_math.h):
// each lane's result equals sincos_fast's bit for bit (tested).
template <class VD>
QUADLAB_ALWAYS_INLINE void sincos_lanes(const VD& x, VD& s, VD& c) {
  using VI = decltype(x < x);
  constexpr int kN = sizeof(VD) / sizeof(double);
  constexpr double kPiOver4 = 7.85398163397448278999e-01;
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;
  constexpr double kPio2_2 = 6.07710050630396597660e-11;
  constexpr double kPio2_3 = 2.02226624879595063154e-21;
  constexpr double kRound = 6755399441055744.0;
  const VD zero = {};
  const VI izero = {};
  const VD ax = (VD)((VI)x & 0x7fffffffffffffffLL);
  const VI small = ax <= kPiOver4;
  const VD big = x * kTwoOverPi + kRound;
  const VD kd = small ? zero : big - kRound;
  const VD r = ((x - kd * kPio2_1) - kd * kPio2_2) - kd * kPio2_3;
  const VI quadrant = small ? izero : ((VI)big & 3);
  const VD z = r * r;
  const VD z2 = z * z;
  const VD z4 = z2 * z2;
  const VD as = -1.66666666666666324348e-01 + z * 8.33333333332248946124e-03;
  const VD bs = -1.98412698298579493134e-04 + z * 2.75573137070700676789e-06;
  const VD cs = -2.50507602534068634195e-08 + z * 1.58969099521155010221e-10;
  const VD ac = 4.16666666666666019037e-02 + z * -1.38888888888741095749e-03;
  const VD bc = 2.48015872894767294178e-05 + z * -2.75573143513906633035e-07;
  const VD cc = 2.08757232129817482790e-09 + z * -1.13596475577881948265e-11;
  const VD ps = (r * z) * ((as + z2 * bs) + z4 * cs) + r;
  const VD pc = z2 * ((ac + z2 * bc) + z4 * cc) + (1.0 - 0.5 * z);
  const VI swap = (quadrant & 1) != 0;
  const VI sneg = (quadrant & 2) != 0;
  const VI cneg = ((quadrant ^ (quadrant >> 1)) & 1) != 0;
  const VD s0 = swap ? pc : ps;
  const VD c0 = swap ? ps : pc;
  s = sneg ? -s0 : s0;
  c = cneg ? -c0 : c0;
  const VI ok = ax < 1e5;  // false for |x| ≥ 1e5 and NaN: libm, as sincos_fast does
  bool all_ok = true;
  for (int l = 0; l < kN; ++l) all_ok &= ok[l] != 0;
  if (!all_ok) [[unlikely]] {
    for (int l = 0; l < kN; ++l) {
      if (ok[l] == 0) {
        s[l] = std::sin(x[l]);
        c[l] = std::cos(x[l]);
      }
    }
  }
}

// Per-run constants shared by all lanes (scalars, broadcast by the vector arithmetic).
struct Shared {
  double h, hh, h6, hsq6;       // h, h/2, h/6, h²/6
  double hover;                 // ū₁
  double a, w, aw, vzr, x0, y0, z0, psi0;
  double sh, ch, sf, cf;        // sin/cos of ω·h/2 and ω·h
  double K[4][kLoopStateSize];
};

Shared make_shared(const HoverLqiController& c) {
  Shared sh{};
  sh.h = c.dt_s;
  sh.hh = 0.5 * c.dt_s;
  sh.h6 = c.dt_s / 6.0;
  sh.hsq6 = c.dt_s * c.dt_s / 6.0;
  sh.hover = c.hover_thrust_N;
  const HelixReference& r = c.reference;
  sh.a = r.radius_m;
  sh.w = r.rate_rad_s;
  sh.aw = r.radius_m * r.rate_rad_s;
  sh.vzr = r.climb_rate_m_s;
  sh.x0 = r.x0_m;
  sh.y0 = r.y0_m;
  sh.z0 = r.z0_m;
  sh.psi0 = r.yaw_rad;
  sincos_fast(r.rate_rad_s * sh.hh, sh.sh, sh.ch);
  sincos_fast(r.rate_rad_s * sh.h, sh.sf, sh.cf);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < kLoopStateSize; ++j) sh.K[i][j] = c.K(i, j);
  return sh;
}

// One SIMD block of trajectories (V = double for the single engine): state, per-lane vehicle
// constants and actuator.
template <class V>
struct Block {
  V s[kLoopStateSize];
  V inv_m, grav, jr_omega, dzy, dxz, dyx, inv_ixx, inv_iyy, inv_izz;
  V act[4];                    // motor-lag output a_k
  V gain[4], offset[4];
  V alpha0, alpha_h, alpha_f;  // a(t_k + c h) = u + (a_k − u)·alpha_c, c = 0, 1/2, 1
};

template <class V>
void set_vehicle_lane(Block<V>& b, int lane, const QuadrotorParams& P) {
  auto set = [lane](V& v, double x) {
    if constexpr (sizeof(V) == sizeof(double)) {
      (void)lane;
      v = x;
    } else {
      v[lane] = x;
    }
  };
  set(b.inv_m, 1.0 / P.mass_kg);
  set(b.grav, P.gravity_m_s2);
  set(b.jr_omega, P.rotor_inertia_kg_m2 * P.gyro_rotor_speed_rad_s);
  set(b.dzy, P.Izz_kg_m2 - P.Iyy_kg_m2);
  set(b.dxz, P.Ixx_kg_m2 - P.Izz_kg_m2);
  set(b.dyx, P.Iyy_kg_m2 - P.Ixx_kg_m2);
  set(b.inv_ixx, 1.0 / P.Ixx_kg_m2);
  set(b.inv_iyy, 1.0 / P.Iyy_kg_m2);
  set(b.inv_izz, 1.0 / P.Izz_kg_m2);
}

// Sines and cosines of the twelve stage angles ang[0..2][stage 0..3] (φ, θ, ψ).
template <class V>
QUADLAB_ALWAYS_INLINE void stage_trig(const V (&ang)[3][4], V (&sn)[3][4], V (&cs)[3][4]) {
  if constexpr (sizeof(V) == sizeof(double)) {
    // One trajectory: the four stages of an angle share one 4-lane vector.
    for (int a = 0; a < 3; ++a) {
      const v4d x = {ang[a][0], ang[a][1], ang[a][2], ang[a][3]};
      v4d s, c;
      sincos_lanes(x, s, c);
      for (int j = 0; j < 4; ++j) {
        sn[a][j] = s[j];
        cs[a][j] = c[j];
      }
    }
  } else {
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < 4; ++j) sincos_lanes(ang[a][j], sn[a][j], cs[a][j]);
  }
}

// Pairwise (tree) dot product of gain row `row` with e over the listed indices.
template <class V, int N>
QUADLAB_ALWAYS_INLINE void dot_tree(const double* row, const V* e, const int (&idx)[N], V& out) {
  V t[N];
  for (int i = 0; i < N; ++i) t[i] = row[idx[i]] * e[idx[i]];
  for (int w = 1; w < N; w *= 2)
    for (int i = 0; i + w < N; i += 2 * w) t[i] = t[i] + t[i + w];
  out = t[0];
}

constexpr int kAll[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};

// One closed-loop RK4 step at step index k for every lane of b.
template <class V, bool kBlockGain, bool kActuator, bool kInitActuator = false>
QUADLAB_ALWAYS_INLINE void step(const Shared& c, Block<V>& b, long k) {
  V* s = b.s;
  // Reference at t, t + h/2, t + h (shared by all lanes).
  const double t = static_cast<double>(k) * c.h;
  double s0r, c0r;
  sincos_fast(c.w * t, s0r, c0r);
  const double xr0 = c.x0 + c.a * s0r;
  const double xrh = c.x0 + c.a * (s0r * c.ch + c0r * c.sh);
  const double xrf = c.x0 + c.a * (s0r * c.cf + c0r * c.sf);
  const double yr0 = c.y0 + c.a * c0r;
  const double yrh = c.y0 + c.a * (c0r * c.ch - s0r * c.sh);
  const double yrf = c.y0 + c.a * (c0r * c.cf - s0r * c.sf);
  const double zr0 = c.z0 + c.vzr * t;
  const double zrh = c.z0 + c.vzr * (t + c.hh);
  const double zrf = c.z0 + c.vzr * (t + c.h);

  // Sampled control u_k = ū − K (s − s_ref).
  V e[kLoopStateSize];
  for (int i = 0; i < kLoopStateSize; ++i) e[i] = s[i];
  e[kX] = s[kX] - xr0;
  e[kY] = s[kY] - yr0;
  e[kZ] = s[kZ] - zr0;
  e[kVx] = s[kVx] - c.aw * c0r;
  e[kVy] = s[kVy] + c.aw * s0r;
  e[kVz] = s[kVz] - c.vzr;
  e[kPsi] = s[kPsi] - c.psi0;
  V u[4];
  if constexpr (kBlockGain) {
    dot_tree(c.K[kU1], e, kAlt, u[kU1]);
    dot_tree(c.K[kU2], e, kLateral, u[kU2]);
    dot_tree(c.K[kU3], e, kLateral, u[kU3]);
    dot_tree(c.K[kU4], e, kYaw, u[kU4]);
  } else {
    for (int i = 0; i < 4; ++i) dot_tree(c.K[i], e, kAll, u[i]);
  }
  u[kU1] = c.hover - u[kU1];
  for (int i = 1; i < 4; ++i) u[i] = -u[i];

  // Applied input at the stage times t, t + h/2, t + h.
  V U0[4], Uh[4], Uf[4];
  if constexpr (kActuator) {
    for (int i = 0; i < 4; ++i) {
      if constexpr (kInitActuator) b.act[i] = u[i];
      const V d = b.act[i] - u[i];
      const V w0 = u[i] + d * b.alpha0;
      const V wh = u[i] + d * b.alpha_h;
      const V wf = u[i] + d * b.alpha_f;
      U0[i] = b.gain[i] * w0 + b.offset[i];
      Uh[i] = b.gain[i] * wh + b.offset[i];
      Uf[i] = b.gain[i] * wf + b.offset[i];
      b.act[i] = wf;
    }
  } else {
    for (int i = 0; i < 4; ++i) U0[i] = Uh[i] = Uf[i] = u[i];
  }

  // Rotational stages: rates (p, q, r) and angles (φ, θ, ψ) at stages 1..4.
  const V p = s[kP], q = s[kQ], r = s[kR];
  V rate[3][4], drate[3][4], ang[3][4];
  const V* Us[4] = {U0, Uh, Uh, Uf};
  const double cstage[4] = {0.0, c.hh, c.hh, c.h};
  for (int j = 0; j < 4; ++j) {
    if (j == 0) {
      rate[0][0] = p;
      rate[1][0] = q;
      rate[2][0] = r;
      for (int a = 0; a < 3; ++a) ang[a][0] = s[kPhi + a];
    } else {
      for (int a = 0; a < 3; ++a) {
        rate[a][j] = s[kP + a] + cstage[j] * drate[a][j - 1];
        ang[a][j] = s[kPhi + a] + cstage[j] * rate[a][j - 1];
      }
    }
    const V pj = rate[0][j], qj = rate[1][j], rj = rate[2][j];
    drate[0][j] = (Us[j][kU2] - qj * (rj * b.dzy + b.jr_omega)) * b.inv_ixx;
    drate[1][j] = (Us[j][kU3] + pj * (b.jr_omega - rj * b.dxz)) * b.inv_iyy;
    drate[2][j] = (Us[j][kU4] - (pj * qj) * b.dyx) * b.inv_izz;
  }

  V sn[3][4], cs[3][4];
  stage_trig<V>(ang, sn, cs);

  // Accelerations at the stages.
  V acc[3][4];
  for (int j = 0; j < 4; ++j) {
    const V tpm = Us[j][kU1] * b.inv_m;
    const V cphi_stheta = cs[0][j] * sn[1][j];
    acc[0][j] = -(cphi_stheta * cs[2][j] + sn[0][j] * sn[2][j]) * tpm;
    acc[1][j] = -(cphi_stheta * sn[2][j] - sn[0][j] * cs[2][j]) * tpm;
    acc[2][j] = b.grav - (cs[0][j] * cs[1][j]) * tpm;
  }

  // Integrators: stage derivatives x_j − x_r(t_j).
  const double xr[3][3] = {{xr0, xrh, xrf}, {yr0, yrh, yrf}, {zr0, zrh, zrf}};
  for (int a = 0; a < 3; ++a) {
    const V x = s[kX + a], v = s[kVx + a];
    const V k1 = x - xr[a][0];
    const V k2 = (x + c.hh * v) - xr[a][1];
    const V k3 = (x + c.hh * (v + c.hh * acc[a][0])) - xr[a][1];
    const V k4 = (x + c.h * (v + c.hh * acc[a][1])) - xr[a][2];
    s[kXiX + a] = s[kXiX + a] + c.h6 * ((k1 + k4) + 2.0 * (k2 + k3));
    s[kX + a] = x + (c.h * v + c.hsq6 * ((acc[a][0] + acc[a][1]) + acc[a][2]));
    s[kVx + a] = v + c.h6 * ((acc[a][0] + acc[a][3]) + 2.0 * (acc[a][1] + acc[a][2]));
  }
  {
    const V k1 = ang[2][0] - c.psi0, k2 = ang[2][1] - c.psi0, k3 = ang[2][2] - c.psi0,
            k4 = ang[2][3] - c.psi0;
    s[kXiPsi] = s[kXiPsi] + c.h6 * ((k1 + k4) + 2.0 * (k2 + k3));
  }
  for (int a = 0; a < 3; ++a) {
    s[kPhi + a] = s[kPhi + a] + c.h6 * ((rate[a][0] + rate[a][3]) + 2.0 * (rate[a][1] + rate[a][2]));
    s[kP + a] = s[kP + a] + c.h6 * ((drate[a][0] + drate[a][3]) + 2.0 * (drate[a][1] + drate[a][2]));
  }
}

template <class V, bool kBlockGain, bool kActuator>
QUADLAB_ALWAYS_INLINE void run_steps(const Shared& c, Block<V>& b, long first_step, long steps) {
  for (long k = first_step; k < first_step + steps; ++k) step<V, kBlockGain, kActuator>(c, b, k);
}

// ---- batch driver ----------------------------------------------------------------------------

struct BatchJob {
  const Shared* shared;
  bool block_gain;
  const HoverLqiTrajectory* traj;
  long n;
  HoverLqiBatchOptions opt;
  HoverLqiBatchResult* out;
};

template <class V>
QUADLAB_ALWAYS_INLINE void run_block_range(const BatchJob& job) {
  constexpr int kW = sizeof(V) / sizeof(double);
  const Shared& c = *job.shared;
  const long rec = job.opt.record_every;
  const long nsamp = job.out->samples_per_trajectory;
  for (long i0 = 0; i0 < job.n; i0 += kW) {
    Block<V> b;
    int lane_of[kW];
    for (int l = 0; l < kW; ++l) lane_of[l] = static_cast<int>(std::min<long>(i0 + l, job.n - 1) - i0);
    for (int l = 0; l < kW; ++l) {
      const HoverLqiTrajectory& tr = job.traj[i0 + lane_of[l]];
      set_vehicle_lane(b, l, tr.vehicle);
      for (int i = 0; i < kLoopStateSize; ++i) b.s[i][l] = tr.initial_state[i];
      for (int i = 0; i < 4; ++i) {
        b.gain[i][l] = tr.input_gain[i];
        b.offset[i][l] = tr.input_offset[i];
      }
      const double tau = tr.motor_time_constant_s;
      b.alpha0[l] = tau > 0.0 ? 1.0 : 0.0;
      b.alpha_h[l] = tau > 0.0 ? std::exp(-0.5 * c.h / tau) : 0.0;
      b.alpha_f[l] = tau > 0.0 ? std::exp(-c.h / tau) : 0.0;
    }
    auto record = [&](long j) {
      for (int l = 0; l < kW; ++l) {
        if (i0 + l >= job.n) break;
        LoopState& dst = job.out->samples[static_cast<size_t>((i0 + l) * nsamp + j)];
        for (int i = 0; i < kLoopStateSize; ++i) dst[i] = b.s[i][l];
      }
    };
    long done = 0;
    if (rec > 0) record(0);
    const long chunk = rec > 0 ? rec : job.opt.steps;
    while (done < job.opt.steps) {
      const long m = std::min(chunk, job.opt.steps - done);
      long k = job.opt.first_step + done;
      long left = m;
      if (done == 0) {  // first step: the lag output starts at the first command
        if (job.block_gain) {
          step<V, true, true, true>(c, b, k);
        } else {
          step<V, false, true, true>(c, b, k);
        }
        ++k;
        --left;
      }
      if (job.block_gain) {
        run_steps<V, true, true>(c, b, k, left);
      } else {
        run_steps<V, false, true>(c, b, k, left);
      }
      done += m;
      if (rec > 0 && m == rec) record(done / rec);
    }
    for (int l = 0; l < kW; ++l) {
      if (i0 + l >= job.n) break;
      LoopState& dst = job.out->final_state[static_cast<size_t>(i0 + l)];
      for (int i = 0; i < kLoopStateSize; ++i) dst[i] = b.s[i][l];
      job.out->finite[static_cast<size_t>(i0 + l)] = dst.allFinite();
    }
  }
}

__attribute__((target("avx512f"))) void run_avx512(const BatchJob& job) { run_block_range<v8d>(job); }
__attribute__((target("avx2"))) void run_avx2(const BatchJob& job) { run_block_range<v4d>(job); }
void run_sse2(const BatchJob& job) { run_block_range<v2d>(job); }

enum class Isa { kSse2, kAvx2, kAvx512 };

Isa detect_isa() {
  static const Isa isa = [] {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return Isa::kAvx512;
    if (__builtin_cpu_supports("avx2")) return Isa::kAvx2;
    return Isa::kSse2;
  }();
  return isa;
}

void require_finite_value(double v, const char* what) {
  if (!std::isfinite(v)) throw InputError(fmt::format("{} must be finite, got {}", what, v));
}

}  // namespace

// ---- public API ------------------------------------------------------------------------------

HoverLqiController HoverLqiController::from_workload(const HoverLqiWorkload& workload) {
  HoverLqiController c;
  c.K = workload.K;
  c.hover_thrust_N = workload.params.hover_thrust_N();
  c.reference = HelixReference{};
  c.dt_s = workload.dt_s;
  return c;
}

HoverLqiTrajectory issue8_trajectory(const HoverLqiWorkload& workload) {
  HoverLqiTrajectory t;
  t.vehicle = workload.params;
  return t;
}

namespace detail {

bool has_block_structure(const LoopGain& K) {
  LoopGain mask = LoopGain::Zero();
  for (int j : kAlt) mask(kU1, j) = 1;
  for (int j : kYaw) mask(kU4, j) = 1;
  for (int j : kLateral) mask(kU2, j) = mask(kU3, j) = 1;
  const double kmax = K.cwiseAbs().maxCoeff();
  const double off = (K.array() * (1.0 - mask.array())).abs().maxCoeff();
  return off <= 1e-12 * kmax;
}

LoopState hover_lqi_run_single(const HoverLqiController& controller, bool block_gain,
                               const QuadrotorParams& vehicle, const LoopState& s0, long first_step,
                               long steps) {
  const Shared c = make_shared(controller);
  Block<double> b{};
  set_vehicle_lane(b, 0, vehicle);
  for (int i = 0; i < kLoopStateSize; ++i) b.s[i] = s0[i];
  if (block_gain) {
    run_steps<double, true, false>(c, b, first_step, steps);
  } else {
    run_steps<double, false, false>(c, b, first_step, steps);
  }
  LoopState out;
  for (int i = 0; i < kLoopStateSize; ++i) out[i] = b.s[i];
  return out;
}

}  // namespace detail

HoverLqiBatchSimulator::HoverLqiBatchSimulator(const HoverLqiController& controller)
    : controller_(controller) {
  if (!controller_.K.allFinite()) throw InputError("controller.K has non-finite entries");
  if (!(controller_.dt_s > 0.0) || !std::isfinite(controller_.dt_s)) {
    throw InputError(fmt::format("controller.dt_s must be a positive finite number, got {}", controller_.dt_s));
  }
  require_finite_value(controller_.hover_thrust_N, "controller.hover_thrust_N");
  const HelixReference& r = controller_.reference;
  require_finite_value(r.radius_m, "controller.reference.radius_m");
  require_finite_value(r.rate_rad_s, "controller.reference.rate_rad_s");
  require_finite_value(r.climb_rate_m_s, "controller.reference.climb_rate_m_s");
  require_finite_value(r.x0_m, "controller.reference.x0_m");
  require_finite_value(r.y0_m, "controller.reference.y0_m");
  require_finite_value(r.z0_m, "controller.reference.z0_m");
  require_finite_value(r.yaw_rad, "controller.reference.yaw_rad");
  block_gain_ = detail::has_block_structure(controller_.K);
}

int HoverLqiBatchSimulator::lanes() {
  switch (detect_isa()) {
    case Isa::kAvx512: return 8;
    case Isa::kAvx2: return 4;
    default: return 2;
  }
}

const char* HoverLqiBatchSimulator::isa() {
  switch (detect_isa()) {
    case Isa::kAvx512: return "avx512";
    case Isa::kAvx2: return "avx2";
    default: return "sse2";
  }
}

HoverLqiBatchResult HoverLqiBatchSimulator::run(std::span<const HoverLqiTrajectory> trajectories,
                                                const HoverLqiBatchOptions& options) const {
  HoverLqiBatchResult out;
  run(trajectories, options, out);
  return out;
}

void HoverLqiBatchSimulator::run(std::span<const HoverLqiTrajectory> trajectories,
                                 const HoverLqiBatchOptions& options, HoverLqiBatchResult& out) const {
  if (options.steps < 0) throw InputError(fmt::format("steps must be ≥ 0, got {}", options.steps));
  if (options.first_step < 0) throw InputError(fmt::format("first_step must be ≥ 0, got {}", options.first_step));
  if (options.record_every < 0) {
    throw InputError(fmt::format("record_every must be ≥ 0, got {}", options.record_every));
  }
  for (size_t i = 0; i < trajectories.size(); ++i) {
    const HoverLqiTrajectory& t = trajectories[i];
    const std::string where = fmt::format("trajectory {}: ", i);
    t.vehicle.validate(where + "vehicle.");
    if (t.vehicle.kinematics != Kinematics::kSmallAngle) {
      throw InputError(where + "the batch engine supports small-angle kinematics only");
    }
    if (!t.input_gain.allFinite()) throw InputError(where + "input_gain has non-finite entries");
    if (!t.input_offset.allFinite()) throw InputError(where + "input_offset has non-finite entries");
    if (!(t.motor_time_constant_s >= 0.0) || !std::isfinite(t.motor_time_constant_s)) {
      throw InputError(fmt::format("{}motor_time_constant_s must be ≥ 0 and finite, got {}", where,
                                   t.motor_time_constant_s));
    }
    if (!t.initial_state.allFinite()) throw InputError(where + "initial_state has non-finite entries");
  }
  const size_t n = trajectories.size();
  out.final_state.resize(n);
  out.finite.assign(n, true);
  out.samples_per_trajectory = options.record_every > 0 ? 1 + options.steps / options.record_every : 0;
  out.samples.resize(n * static_cast<size_t>(out.samples_per_trajectory));
  if (n == 0) return;
  const Shared shared = make_shared(controller_);
  const BatchJob job{&shared, block_gain_, trajectories.data(), static_cast<long>(n), options, &out};
  switch (detect_isa()) {
    case Isa::kAvx512: run_avx512(job); break;
    case Isa::kAvx2: run_avx2(job); break;
    default: run_sse2(job); break;
  }
}

}  // namespace quadlab::sim

#pragma GCC pop_options
