// The batch engine's closed-loop kernel (sim/hover_lqi_batch.h), also instantiated in scalar code
// for one trajectory (detail::hover_lqi_run_single, the bitwise check of a batch lane; about 1,370
// instructions per step in scalar code, callgrind). The single-trajectory engine
// (src/sim/hover_lqi_loop.cc) restructures its step the same way but holds one trajectory's state
// in 4-lane vectors across the axes instead (448 instructions per step).
//
// RK4 restructured for the small-angle model with the input held over the step: the rotational
// subsystem (φ θ ψ p q r) does not depend on position or velocity, and the accelerations depend
// only on the attitude and the held thrust. So one step is
//   1. the sampled control u_k (block-sparse or dense K, pairwise sums);
//   2. the four RK4 stages of the rotational subsystem (a short scalar chain);
//   3. the sines and cosines of the stage angles (φ, θ, ψ at each of the four stages), one
//      trajectory per SIMD lane;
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
#include <atomic>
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

// sin and cos of one stage angle: sincos_fast for one trajectory (its two SSE2 lanes hold sin and
// cos), sincos_fast_lanes (fast_math.h) for a SIMD block (each lane's result equals sincos_fast's).
template <class V>
QUADLAB_ALWAYS_INLINE void stage_sincos(const V& x, V& s, V& c) {
  if constexpr (sizeof(V) == sizeof(double)) {
    sincos_fast(x, s, c);
  } else {
    sincos_fast_lanes(x, s, c);
  }
}

// Pairwise (tree) dot product of gain row `row` with e over the listed indices.
template <class V, int N>
QUADLAB_ALWAYS_INLINE void dot_tree(const double* row, const V* e, const int (&idx)[N], V& out) {
  V t[N];
#pragma GCC unroll 16
  for (int i = 0; i < N; ++i) t[i] = row[idx[i]] * e[idx[i]];
#pragma GCC unroll 4
  for (int w = 1; w < N; w *= 2)
#pragma GCC unroll 16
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
  #pragma GCC unroll 16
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
    #pragma GCC unroll 16
    for (int i = 0; i < 4; ++i) dot_tree(c.K[i], e, kAll, u[i]);
  }
  u[kU1] = c.hover - u[kU1];
  #pragma GCC unroll 16
  for (int i = 1; i < 4; ++i) u[i] = -u[i];

  // Applied input at the stage times t, t + h/2, t + h.
  V U0[4], Uh[4], Uf[4];
  if constexpr (kActuator) {
    #pragma GCC unroll 16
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
    #pragma GCC unroll 16
    for (int i = 0; i < 4; ++i) U0[i] = Uh[i] = Uf[i] = u[i];
  }

  // The four stages streamed one after the other (few live values: no spills), each adding its
  // contribution to the RK4 sums; weights 1, 2, 2, 1 as ((k1 + 2 k2) + 2 k3) + k4.
  const V* Us[4] = {U0, Uh, Uh, Uf};
  const double cstage[4] = {0.0, c.hh, c.hh, c.h};
  const double xr[3][4] = {{xr0, xrh, xrh, xrf}, {yr0, yrh, yrh, yrf}, {zr0, zrh, zrh, zrf}};
  V rate[3], drate[3], ang[3];
  V sum_rate[3], sum_drate[3], sum_acc[3], sum_acc3[3], sum_xi[3];
  V sum_psi{};  // set at j = 0 (initialised only for -Wmaybe-uninitialized at -O1)
  V acc[3];
#pragma GCC unroll 4
  for (int j = 0; j < 4; ++j) {
    if (j == 0) {
#pragma GCC unroll 3
      for (int a = 0; a < 3; ++a) {
        rate[a] = s[kP + a];
        ang[a] = s[kPhi + a];
      }
    } else {
#pragma GCC unroll 3
      for (int a = 0; a < 3; ++a) {
        ang[a] = s[kPhi + a] + cstage[j] * rate[a];  // uses the previous stage's rate
        rate[a] = s[kP + a] + cstage[j] * drate[a];  // and its rate derivative
      }
    }
    drate[0] = (Us[j][kU2] - rate[1] * (rate[2] * b.dzy + b.jr_omega)) * b.inv_ixx;
    drate[1] = (Us[j][kU3] + rate[0] * (b.jr_omega - rate[2] * b.dxz)) * b.inv_iyy;
    drate[2] = (Us[j][kU4] - (rate[0] * rate[1]) * b.dyx) * b.inv_izz;
    V sphi, cphi, sth, cth, spsi, cpsi;
    stage_sincos(ang[0], sphi, cphi);
    stage_sincos(ang[1], sth, cth);
    stage_sincos(ang[2], spsi, cpsi);
    // Integrator stage derivatives x_j − x_r(t_j) from the stage positions (before acc is
    // overwritten: stages 3 and 4 use the accelerations of stages 1 and 2).
    V kxi[3];
#pragma GCC unroll 3
    for (int a = 0; a < 3; ++a) {
      const V x = s[kX + a], v = s[kVx + a];
      if (j == 0) kxi[a] = x - xr[a][0];
      if (j == 1) kxi[a] = (x + c.hh * v) - xr[a][1];
      if (j == 2) kxi[a] = (x + c.hh * (v + c.hh * acc[a])) - xr[a][2];
      if (j == 3) kxi[a] = (x + c.h * (v + c.hh * acc[a])) - xr[a][3];
    }
    const V tpm = Us[j][kU1] * b.inv_m;
    const V cphi_sth = cphi * sth;
    acc[0] = -(cphi_sth * cpsi + sphi * spsi) * tpm;
    acc[1] = -(cphi_sth * spsi - sphi * cpsi) * tpm;
    acc[2] = b.grav - (cphi * cth) * tpm;
    const V kpsi = ang[2] - c.psi0;
    if (j == 0) {
#pragma GCC unroll 3
      for (int a = 0; a < 3; ++a) {
        sum_rate[a] = rate[a];
        sum_drate[a] = drate[a];
        sum_acc[a] = acc[a];
        sum_acc3[a] = acc[a];
        sum_xi[a] = kxi[a];
      }
      sum_psi = kpsi;
    } else if (j < 3) {
#pragma GCC unroll 3
      for (int a = 0; a < 3; ++a) {
        sum_rate[a] = sum_rate[a] + 2.0 * rate[a];
        sum_drate[a] = sum_drate[a] + 2.0 * drate[a];
        sum_acc[a] = sum_acc[a] + 2.0 * acc[a];
        sum_acc3[a] = sum_acc3[a] + acc[a];
        sum_xi[a] = sum_xi[a] + 2.0 * kxi[a];
      }
      sum_psi = sum_psi + 2.0 * kpsi;
    } else {
#pragma GCC unroll 3
      for (int a = 0; a < 3; ++a) {
        sum_rate[a] = sum_rate[a] + rate[a];
        sum_drate[a] = sum_drate[a] + drate[a];
        sum_acc[a] = sum_acc[a] + acc[a];
        sum_xi[a] = sum_xi[a] + kxi[a];
      }
      sum_psi = sum_psi + kpsi;
    }
  }

  // RK4 update; positions in closed form x' = x + h v + h²/6 (a₁ + a₂ + a₃).
#pragma GCC unroll 3
  for (int a = 0; a < 3; ++a) {
    s[kX + a] = s[kX + a] + (c.h * s[kVx + a] + c.hsq6 * sum_acc3[a]);
    s[kVx + a] = s[kVx + a] + c.h6 * sum_acc[a];
    s[kXiX + a] = s[kXiX + a] + c.h6 * sum_xi[a];
    s[kPhi + a] = s[kPhi + a] + c.h6 * sum_rate[a];
    s[kP + a] = s[kP + a] + c.h6 * sum_drate[a];
  }
  s[kXiPsi] = s[kXiPsi] + c.h6 * sum_psi;
}

// Local copies of the constants and the block: the state stores cannot alias them, so the
// compiler keeps the state in registers and does not reload the constants after every store.
template <class V, bool kBlockGain, bool kActuator>
QUADLAB_ALWAYS_INLINE void run_steps(const Shared& shared, Block<V>& block, long first_step, long steps) {
  const Shared c = shared;
  Block<V> b = block;
  for (long k = first_step; k < first_step + steps; ++k) step<V, kBlockGain, kActuator>(c, b, k);
  block = b;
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

Isa cpu_isa() {
  static const Isa isa = [] {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return Isa::kAvx512;
    if (__builtin_cpu_supports("avx2")) return Isa::kAvx2;
    return Isa::kSse2;
  }();
  return isa;
}

std::atomic<int> g_isa_limit{2};  // detail::set_batch_isa_limit

Isa detect_isa() {
  return static_cast<Isa>(std::min(static_cast<int>(cpu_isa()), g_isa_limit.load(std::memory_order_relaxed)));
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

int set_batch_isa_limit(int level) {
  const int clamped = std::clamp(level, 0, 2);
  g_isa_limit.store(clamped, std::memory_order_relaxed);
  return std::min(clamped, static_cast<int>(cpu_isa()));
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
