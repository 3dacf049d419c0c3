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

/// The bits of a float (IEEE binary32 on both targets).
inline uint32_t float_bits(float x) {
  uint32_t u;
  __builtin_memcpy(&u, &x, sizeof u);
  return u;
}
inline float float_from_bits(uint32_t u) {
  float x;
  __builtin_memcpy(&x, &u, sizeof x);
  return x;
}

/// Coefficients of the arctangent, all multiplied by one scale factor (1 for degrees). The control
/// step uses the set scaled by the filter weight 1 − α, which saves a multiplication per step.
struct AtanCoefficients {
  float c[4];   ///< polynomial (see above) × scale
  float q45;    ///< 45° × scale
  float q90;    ///< 90° × scale
  float q180;   ///< 180° × scale
};

/// The coefficients × scale (rounded once to float).
inline AtanCoefficients atan_coefficients(float scale) {
  const AtanCoefficients k = {{5.729564251e+01f * scale, -1.908761373e+01f * scale,
                               1.121908125e+01f * scale, -6.176356438e+00f * scale},
                              45.0f * scale,
                              90.0f * scale,
                              180.0f * scale};
  return k;
}

/// scale · atan2(y, x) in degrees for the coefficients of atan_coefficients(scale).
/// y, x must not be NaN. The folding works on the bit patterns: |·| clears the sign bit, and two
/// non-negative floats compare like their bit patterns as integers — cheap on an 8-bit CPU.
inline float atan2_scaled(float y, float x, const AtanCoefficients& k) {
  const float kTanPi8 = 0.41421356f;
  const uint32_t kSign = 0x80000000u;
  const uint32_t by = float_bits(y);
  const uint32_t bx = float_bits(x);
  uint32_t a_bits = by & ~kSign;  // |y|
  uint32_t b_bits = bx & ~kSign;  // |x|
  const bool swapped = a_bits > b_bits;
  if (swapped) {
    const uint32_t t = a_bits;
    a_bits = b_bits;
    b_bits = t;
  }
  if (b_bits == 0) return 0.0f;  // y = x = 0
  const float a = float_from_bits(a_bits);  // 0 ≤ a ≤ b
  const float b = float_from_bits(b_bits);
  float r;
  if (a > kTanPi8 * b) {  // 45° + atan((a − b)/(a + b))
    const float z = (a - b) / (a + b);
    const float z2 = z * z;
    r = k.q45 + z * (k.c[0] + z2 * (k.c[1] + z2 * (k.c[2] + z2 * k.c[3])));
  } else {
    const float z = a / b;
    const float z2 = z * z;
    r = z * (k.c[0] + z2 * (k.c[1] + z2 * (k.c[2] + z2 * k.c[3])));
  }
  if (swapped) r = k.q90 - r;
  if (bx & kSign) r = k.q180 - r;
  return (by & kSign) ? -r : r;
}

/// atan2(y, x) in degrees, in [−180°, 180°]; atan2_deg(±0, ±0) = 0. Error ≤ 2e-5° (see above).
inline float atan2_deg(float y, float x) {
  const AtanCoefficients k = atan_coefficients(1.0f);  // folded at compile time
  return atan2_scaled(y, x, k);
}

}  // namespace embedded
}  // namespace quadlab

#endif  // QUADLAB_EMBEDDED_FAST_MATH_H
