// quadlab embedded code: fast arctangents in degrees.
//
// avr-libc's atan2 costs about 2,850 cycles per call on the ATmega328P (atan 2,330). The general
// float atan2_deg here costs one float division, four multiplications and three to five
// additions. Method:
//   1. Fold (y, x) into the first octant: a = |y|, b = |x|, swapped so that a ≤ b (the result is
//      then 90° − ·, 180° − ·, and the sign of y is applied at the end).
//   2. Pick a sector of the octant by comparing squares (for integer inputs exactly in integer
//      arithmetic, mpu6050.h):  sector 0: a²/b² ≤ 1/16 − 1/128 (θ ≤ 13.16°);  sector 2:
//      a²/b² > 1/2 + 1/64 (θ > 35.68°);  sector 1 in between. Each sector has a centre c whose
//      arctangent is a constant and whose product with a or b is exact (a power of two):
//        sector 0: c = 0    z = a/b
//        sector 1: c = 1/2  z = (2a − b)/(2b + a)      atan(a/b) = atan(1/2) + atan(z)
//        sector 2: c = 1    z = (a − b)/(a + b)        atan(a/b) = 45° + atan(z)
//      so that |z| ≤ 0.23829 in every sector, with a single division.
//   3. atan(z) ≈ z·(c0 + c1·z² + c2·z⁴), an odd 5th-degree polynomial fitted to atan on
//      [0, 0.2386] by Lawson's minimax iteration (embedded/tools/fit_atan.py, numpy 1.24).
//      Approximation error ≤ 8.9e-8 rad = 5.1e-6° in exact arithmetic; evaluated in float32 the
//      error of atan2_deg is ≤ 2e-5° (test: src/embedded_host/fast_math_test.cc, dense grid
//      against the double std::atan2).
// The coefficients are those of atan in radians multiplied by 180/π, so the result is in degrees
// with no extra multiplication; all of them can carry one more scale factor.
//
// The control step's accelerometer angle (mpu6050.h) uses a cheaper second arctangent for a
// ratio 0 ≤ z ≤ 1, in fixed point: z is taken from its float bit pattern as ⌊z·2^26⌋ (no float
// operation), and atan(z) is interpolated linearly in a table of 1025 intervals held in flash
// (atan_table.h, embedded/tools/make_atan_table.py) in units of 2^-18 degree, with one 16×16-bit
// integer multiplication. Error ≤ 9.1e-6° (interpolation 4.44e-6°, node rounding 1.91e-6°, step
// rounding 1.91e-6°, truncation of z 0.85e-6°; test: src/firmware/atan_table_test.cc). On the
// ATmega328P it replaces the sector reduction and the polynomial (≈ 1,100–1,250 cycles: five
// float multiplications and up to five additions) by ≈ 150 cycles of integer work.
#ifndef QUADLAB_EMBEDDED_FAST_MATH_H
#define QUADLAB_EMBEDDED_FAST_MATH_H

#include "atan_table.h"
#include "portability.h"

namespace quadlab {
namespace embedded {

/// The bits of a float (IEEE binary32 on both targets).
inline uint32_t float_bits(float x) {
  uint32_t u;
  __builtin_memcpy(&u, &x, sizeof u);
  return u;
}
/// The float whose IEEE binary32 bits are `u`.
inline float float_from_bits(uint32_t u) {
  float x;
  __builtin_memcpy(&x, &u, sizeof x);
  return x;
}

/// Coefficients of the arctangent, all multiplied by one scale factor (1 for degrees).
struct AtanCoefficients {
  float c[3];       ///< polynomial c0, c1, c2 (see above) × scale
  float offset[3];  ///< arctangent of each sector's centre: 0°, atan(1/2), 45° × scale
  float q90;        ///< 90° × scale
  float q180;       ///< 180° × scale
};

/// The coefficients × scale (each rounded once to float).
inline AtanCoefficients atan_coefficients(float scale) {
  const AtanCoefficients k = {{5.7295628733e+01f * scale, -1.9077123622e+01f * scale,
                               1.0688898445e+01f * scale},
                              {0.0f, 26.565051177f * scale, 45.0f * scale},
                              90.0f * scale,
                              180.0f * scale};
  return k;
}

/// Sector (0, 1, 2, see above) of the folded ratio from the squares p = a² ≤ q = b² (any
/// non-negative 32-bit integers): shifts and one subtraction, no multiplication.
inline uint8_t atan_sector(uint32_t p, uint32_t q) {
  if (p > (q >> 1) + (q >> 6)) return 2;   // p/q > 1/2 + 1/64
  if (p > (q >> 4) - (q >> 7)) return 1;   // p/q > 1/16 − 1/128
  return 0;
}

/// scale · atan(a/b) [°] for 0 ≤ a ≤ b, b > 0, in the given sector (atan_sector of a², b², or a
/// float comparison with the same thresholds).
inline float atan_folded(float a, float b, uint8_t sector, const AtanCoefficients& k) {
  float z;
  if (sector == 0) {
    z = a / b;
  } else if (sector == 1) {
    // 2a, 2b exactly by incrementing the exponent (a, b > 0 and normal here: a/b > 0.23).
    const float a2 = float_from_bits(float_bits(a) + 0x800000u);
    const float b2 = float_from_bits(float_bits(b) + 0x800000u);
    z = (a2 - b) / (b2 + a);
  } else {
    z = (a - b) / (a + b);
  }
  const float t = z * z;
  const float r = z * (k.c[0] + t * (k.c[1] + t * k.c[2]));
  return sector == 0 ? r : k.offset[sector] + r;
}

/// scale · atan2(y, x) in degrees for the coefficients of atan_coefficients(scale).
/// y, x must not be NaN; atan2(±0, ±0) = 0. The folding works on the bit patterns: |·| clears the
/// sign bit, and two non-negative floats compare like their bit patterns as integers.
inline float atan2_scaled(float y, float x, const AtanCoefficients& k) {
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
  // The same thresholds as atan_sector, on the ratio: √(1/2 + 1/64), √(1/16 − 1/128).
  const uint8_t sector = a > 0.71807033f * b ? 2 : (a > 0.23385359f * b ? 1 : 0);
  float r = atan_folded(a, b, sector, k);
  if (swapped) r = k.q90 - r;
  if (bx & kSign) r = k.q180 - r;
  return (by & kSign) ? -r : r;
}

/// atan2(y, x) in degrees, in [−180°, 180°]; atan2_deg(±0, ±0) = 0. Error ≤ 2e-5° (see above).
inline float atan2_deg(float y, float x) {
  const AtanCoefficients k = atan_coefficients(1.0f);  // folded at compile time
  return atan2_scaled(y, x, k);
}

/// Units of the fixed-point angles below per degree (2^18).
const int32_t kQ18PerDeg = 262144;
/// 90° in those units.
const int32_t kQ18Per90Deg = 23592960;

/// ⌊z·2^26⌋ for a float 0 ≤ z ≤ 1 + 2^-10 (0 for z < 2^-26; z = 1 gives 2^26), from the bit
/// pattern alone: z = m·2^(e−150) with the biased exponent e and the 24-bit significand m, so
/// z·2^26 = m·2^(e−124). Byte moves and one short shift on the AVR, no float operation.
inline uint32_t unit_to_q26(float z) {
  const uint32_t bits = float_bits(z);
  const uint8_t e = static_cast<uint8_t>(static_cast<uint16_t>(bits >> 16) >> 7);  // sign dropped
  const uint32_t m = (bits & 0x7FFFFFu) | 0x800000u;
  if (e >= 124) return m << (e - 124);  // z ≥ 1/8: at most 3 places (z ≤ 1 + 2^-10 < 2)
  const uint8_t s = static_cast<uint8_t>(124 - e);
  return s < 24 ? m >> s : 0u;
}

/// Node i of kAtanTable: atan(i/1024) [2^-18 °].
inline uint32_t atan_table_node(uint16_t i) {
  const uint8_t* p = kAtanTable + 3u * i;
  return static_cast<uint32_t>(flash_byte(p)) | (static_cast<uint32_t>(flash_byte(p + 1)) << 8) |
         (static_cast<uint32_t>(flash_byte(p + 2)) << 16);
}

/// atan(zq/2^26) in units of 2^-18 degree (kQ18PerDeg) for 0 ≤ zq ≤ 2^26 + 2^16: linear
/// interpolation between the two table nodes around it, the step rounded to nearest. Exact
/// integer arithmetic (the same result on every target); error ≤ 8.3e-6° against atan.
inline int32_t atan_q18(uint32_t zq) {
  const uint16_t i = static_cast<uint16_t>(zq >> 16);  // interval, 0 … 1024
  const uint16_t f = static_cast<uint16_t>(zq);        // position inside it [2^-16]
  const uint32_t t0 = atan_table_node(i);
  const uint16_t d = static_cast<uint16_t>(atan_table_node(static_cast<uint16_t>(i + 1)) - t0);
  return static_cast<int32_t>(t0 + ((static_cast<uint32_t>(d) * static_cast<uint32_t>(f) + 0x8000u) >> 16));
}

}  // namespace embedded
}  // namespace quadlab

#endif  // QUADLAB_EMBEDDED_FAST_MATH_H
