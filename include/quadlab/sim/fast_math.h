// sin and cos of one argument evaluated together, without a libm call: the simulator's inner
// loop needs the six trigonometric values of the Euler angles at every RK4 stage, and in a plain
// loop sin/cos take most of the time (issue 8: 59 % of the instructions).
//
// Method: Cody–Waite reduction r = x − k·π/2 with a three-part π/2 (exact for |x| < 1e5), then the
// minimax polynomials of fdlibm's __kernel_sin/__kernel_cos on |r| ≤ π/4 (degree 13 and 14).
// Accuracy: within 2 ulp of the correctly rounded result on |x| < 1e5 (tested against std::sin/cos
// in sim/fast_math_test.cc); arguments beyond 1e5 in magnitude, and NaN/Inf, fall back to
// std::sin/std::cos.
#pragma once

#include <cmath>

namespace quadlab::sim {

#if defined(__GNUC__)
#define QUADLAB_SIM_VECTOR_TRIG 1
#endif

#ifndef QUADLAB_ALWAYS_INLINE  // the same definition as in models/quadrotor_6dof.h
#if defined(__GNUC__)
#define QUADLAB_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define QUADLAB_ALWAYS_INLINE inline
#endif
#endif

/// Sets s = sin(x), c = cos(x) (see the file comment for accuracy).
inline void sincos_fast(double x, double& s, double& c) {
  if (!(std::abs(x) < 1e5)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  constexpr double kPiOver4 = 7.85398163397448278999e-01;
  long long quadrant = 0;
  double r = x;
  if (!(std::abs(x) <= kPiOver4)) {  // attitude angles usually skip the reduction
    constexpr double kTwoOverPi = 6.36619772367581382433e-01;
    constexpr double kPio2_1 = 1.57079632673412561417e+00;  // first 33 bits of π/2
    constexpr double kPio2_2 = 6.07710050630396597660e-11;  // next 33 bits
    constexpr double kPio2_3 = 2.02226624879595063154e-21;  // the rest
    constexpr double kRound = 6755399441055744.0;           // 1.5·2⁵²: round-to-nearest trick
    const double kd = (x * kTwoOverPi + kRound) - kRound;
    r = ((x - kd * kPio2_1) - kd * kPio2_2) - kd * kPio2_3;
    quadrant = static_cast<long long>(kd) & 3;
  }
  const double z = r * r;
  // fdlibm __kernel_sin / __kernel_cos coefficients (Sun Microsystems, freely distributable):
  //   sin r = r + r·z·(S1 + z·(S2 + … + z·S6)),  cos r = 1 − z/2 + z²·(C1 + z·(C2 + … + z·C6)).
  double ps, pc;
#ifdef QUADLAB_SIM_VECTOR_TRIG
  // Both polynomials at once in one 2-lane vector (SSE2 on x86-64): same IEEE operations, half
  // the instructions.
  // Estrin's scheme (pairs, then z², z⁴) keeps the dependency chain short: an RK4 step is a
  // serial chain of stages, so latency, not instruction count, bounds the simulator.
  typedef double v2d __attribute__((vector_size(16)));
  const double z2 = z * z;
  const v2d zv = {z, z};
  const v2d a = v2d{-1.66666666666666324348e-01, 4.16666666666666019037e-02} +
                zv * v2d{8.33333333332248946124e-03, -1.38888888888741095749e-03};
  const v2d b = v2d{-1.98412698298579493134e-04, 2.48015872894767294178e-05} +
                zv * v2d{2.75573137070700676789e-06, -2.75573143513906633035e-07};
  const v2d cc = v2d{-2.50507602534068634195e-08, 2.08757232129817482790e-09} +
                 zv * v2d{1.58969099521155010221e-10, -1.13596475577881948265e-11};
  const v2d z2v = {z2, z2};
  const v2d p = (a + z2v * b) + (z2v * z2v) * cc;
  const v2d q = v2d{r * z, z2} * p + v2d{r, 1.0 - 0.5 * z};
  ps = q[0];
  pc = q[1];
#else
  ps = r + r * z *
               (-1.66666666666666324348e-01 +
                z * (8.33333333332248946124e-03 +
                     z * (-1.98412698298579493134e-04 +
                          z * (2.75573137070700676789e-06 +
                               z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
  pc = (1.0 - 0.5 * z) +
       z * z *
           (4.16666666666666019037e-02 +
            z * (-1.38888888888741095749e-03 +
                 z * (2.48015872894767294178e-05 +
                      z * (-2.75573143513906633035e-07 +
                           z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
#endif
  switch (quadrant) {
    case 0: s = ps; c = pc; break;
    case 1: s = pc; c = -ps; break;
    case 2: s = -ps; c = -pc; break;
    default: s = -pc; c = ps; break;
  }
}

#ifdef QUADLAB_SIM_VECTOR_TRIG
/// sincos_fast on every lane of a GCC vector of doubles (VD = `double __attribute__((vector_size(16)))`
/// or 32 or 64 bytes): each lane of s, c equals sincos_fast of that lane of x bit for bit (same
/// IEEE operations, lane-wise; tested in sim/fast_math_test.cc). For independent arguments, e.g.
/// the Euler angles of several RK4 stages at once: one polynomial evaluation serves every lane.
/// When every lane has |x| ≤ π/4 (attitude angles) the reduction is skipped; lanes with |x| ≥ 1e5
/// or NaN/Inf fall back to the standard library's sin and cos, as sincos_fast does.
/// Always inlined, so that a caller compiled for a wider instruction set (target attribute) gets
/// its vector registers.
template <class VD>
QUADLAB_ALWAYS_INLINE void sincos_fast_lanes(const VD& x, VD& s, VD& c) {
  using VI = decltype(x < x);
  constexpr int kN = sizeof(VD) / sizeof(double);
  constexpr double kPiOver4 = 7.85398163397448278999e-01;
  const VD ax = (VD)((VI)x & 0x7fffffffffffffffLL);
  const VI small = ax <= kPiOver4;
  long long all_lanes = small[0];  // −1 when every lane is small
  for (int l = 1; l < kN; ++l) all_lanes &= small[l];
  const bool all_small = all_lanes != 0;
  VD r = x;
  VI quadrant = {};
  if (!all_small) {
    constexpr double kTwoOverPi = 6.36619772367581382433e-01;
    constexpr double kPio2_1 = 1.57079632673412561417e+00;
    constexpr double kPio2_2 = 6.07710050630396597660e-11;
    constexpr double kPio2_3 = 2.02226624879595063154e-21;
    constexpr double kRound = 6755399441055744.0;
    const VD zero = {};
    const VI izero = {};
    const VD big = x * kTwoOverPi + kRound;
    const VD kd = small ? zero : big - kRound;  // small lanes: r = x exactly, as sincos_fast
    r = ((x - kd * kPio2_1) - kd * kPio2_2) - kd * kPio2_3;
    quadrant = small ? izero : ((VI)big & 3);  // low mantissa bits of 1.5·2⁵² + k are k mod 4
  }
  const VD z = r * r;
  const VD z2 = z * z;
  const VD z4 = z2 * z2;
  // sincos_fast's Estrin scheme, its sin and cos lanes as separate vectors.
  const VD as = -1.66666666666666324348e-01 + z * 8.33333333332248946124e-03;
  const VD bs = -1.98412698298579493134e-04 + z * 2.75573137070700676789e-06;
  const VD cs = -2.50507602534068634195e-08 + z * 1.58969099521155010221e-10;
  const VD ac = 4.16666666666666019037e-02 + z * -1.38888888888741095749e-03;
  const VD bc = 2.48015872894767294178e-05 + z * -2.75573143513906633035e-07;
  const VD cc = 2.08757232129817482790e-09 + z * -1.13596475577881948265e-11;
  const VD ps = (r * z) * ((as + z2 * bs) + z4 * cs) + r;
  const VD pc = z2 * ((ac + z2 * bc) + z4 * cc) + (1.0 - 0.5 * z);
  if (all_small) {
    s = ps;
    c = pc;
    return;
  }
  const VI swap = (quadrant & 1) != 0;
  const VI sneg = (quadrant & 2) != 0;
  const VI cneg = ((quadrant ^ (quadrant >> 1)) & 1) != 0;
  const VD s0 = swap ? pc : ps;
  const VD c0 = swap ? ps : pc;
  s = sneg ? -s0 : s0;
  c = cneg ? -c0 : c0;
  for (int l = 0; l < kN; ++l) {
    if (!(ax[l] < 1e5)) {  // |x| ≥ 1e5 or NaN
      s[l] = std::sin(x[l]);
      c[l] = std::cos(x[l]);
    }
  }
}
#endif

}  // namespace quadlab::sim
