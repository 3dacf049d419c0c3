// quadlab embedded code: a fast four-quadrant arctangent in degrees.
//
// avr-libc's atan2 costs about 2,400 cycles per call on the ATmega328P; this one costs one
// float division, five multiplications and a few additions. Method:
//   1. Fold (y, x) into the first octant: a = |y|, b = |x|, swapped so that a ≤ b.
//   2. Reduce the octant further with atan(a/b) = 45° + atan((a − b)/(a + b)) when
//      a > tan(22.5°)·b, so that the polynomial argument z satisfies |z| ≤ tan(22.5°) = 0.41421
//      — the reduction chooses numerator and denominator BEFORE the single division.
//   3. atan(z) ≈ z·(c0 + c1·z² + c2·z⁴ + c3·z⁶), a 7th-degree odd polynomial fitted to atan on
//      [0, tan(22.5°)] by iteratively reweighted least squares (Lawson's minimax algorithm;
//      numpy, see docs/firmware.md). Its approximation error is ≤ 1.09e-7 rad = 6.2e-6°
//      in exact arithmetic; evaluated in float32 the total error of atan2_deg is ≤ 2e-5°
//      (checked against the double atan2 on a dense grid in src/embedded_host/fast_math_test.cc).
//   4. Undo the folding (90° − ·, 180° − ·, sign).
// The coefficients are those of atan in radians multiplied by 180/π, so the result is in degrees
// with no extra multiplication.
#ifndef QUADLAB_EMBEDDED_FAST_MATH_H
#define QUADLAB_EMBEDDED_FAST_MATH_H

#include "portability.h"

namespace quadlab {
namespace embedded {

/// atan2(y, x) in degrees, in (−180°, 180°]; atan2_deg(0, 0) = 0. Error ≤ 2e-5° (see above).
inline float atan2_deg(float y, float x) {
  const float kTanPi8 = 0.41421356f;
  const float kC0 = 5.729564251e+01f;
  const float kC1 = -1.908761373e+01f;
  const float kC2 = 1.121908125e+01f;
  const float kC3 = -6.176356438e+00f;
  float ay = abs_f(y);
  float ax = abs_f(x);
  const bool swapped = ay > ax;
  if (swapped) {
    const float t = ay;
    ay = ax;
    ax = t;
  }
  if (ax == 0.0f) return 0.0f;  // y = x = 0
  float offset = 0.0f;
  float num = ay;
  float den = ax;
  if (ay > kTanPi8 * ax) {
    num = ay - ax;
    den = ay + ax;
    offset = 45.0f;
  }
  const float z = num / den;
  const float z2 = z * z;
  float a = offset + z * (kC0 + z2 * (kC1 + z2 * (kC2 + z2 * kC3)));
  if (swapped) a = 90.0f - a;
  if (x < 0.0f) a = 180.0f - a;
  return y < 0.0f ? -a : a;
}

}  // namespace embedded
}  // namespace quadlab

#endif  // QUADLAB_EMBEDDED_FAST_MATH_H
