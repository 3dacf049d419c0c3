// quadlab embedded code: the MPU6050 inertial sensor as the rig uses it (thesis 000, App. B).
//
// Full-scale ranges after reset: accelerometer ±2 g → 16384 LSB/g, gyroscope ±250 °/s →
// 131 LSB/(°/s). The rig pivots about the sensor's y axis; its pitch angle from gravity is
//   θ_acc = atan(−a_x / √(a_y² + a_z²))                       (thesis, App. B)
// and its rate is the y gyro. Registers are big-endian int16.
#ifndef QUADLAB_EMBEDDED_MPU6050_H
#define QUADLAB_EMBEDDED_MPU6050_H

#include "fast_math.h"
#include "portability.h"

namespace quadlab {
namespace embedded {
namespace mpu6050 {

const uint8_t kAddress = 0x68;       ///< I2C address with AD0 low
const uint8_t kRegPwrMgmt1 = 0x6B;   ///< write 0 to wake the sensor up
const uint8_t kRegAccelXoutH = 0x3B;  ///< ACCEL_XOUT_H: ax, ay, az (6 bytes)
const uint8_t kRegGyroXoutH = 0x43;   ///< GYRO_XOUT_H: gx, gy (, gz) (6 bytes)
const float kAccelLsbPerG = 16384.0f;       ///< ±2 g range
const float kGyroLsbPerDegS = 131.0f;       ///< ±250 °/s range
const float kStandardGravity = 9.80665f;    ///< m/s² per g
const float kPi = 3.14159265f;

/// One reading of the registers the rig uses, as the sensor reports them [LSB].
struct RawSample {
  int16_t accel[3];  ///< a_x, a_y, a_z
  int16_t gyro[2];   ///< g_x, g_y
};

/// Big-endian register pair → int16 (the sensor sends the high byte first).
inline int16_t from_be(uint8_t high, uint8_t low) {
  return static_cast<int16_t>(static_cast<uint16_t>((static_cast<uint16_t>(high) << 8) | low));
}

/// Acceleration [m/s²] from a raw accelerometer count.
inline float accel_m_s2(int16_t raw) { return (static_cast<float>(raw) / kAccelLsbPerG) * kStandardGravity; }

/// Acceleration [g] from a raw accelerometer count.
inline float accel_g(int16_t raw) { return static_cast<float>(raw) / kAccelLsbPerG; }

/// Angular rate [°/s] from a raw gyro count.
inline float gyro_deg_s(int16_t raw) { return static_cast<float>(raw) * (1.0f / kGyroLsbPerDegS); }

/// Angular rate [rad/s] from a raw gyro count.
inline float gyro_rad_s(int16_t raw) { return gyro_deg_s(raw) * (kPi / 180.0f); }

/// The same angle times the scale of `k` (atan_coefficients): the control step uses 1 − α.
/// y = −a_x and x = √(a_y² + a_z²) ≥ 0, so atan2(y, x) = ±atan(min/max) folded once (x never
/// negative). The octant swap and the sector (fast_math.h) are chosen in exact integer arithmetic
/// on the squares y² and a_y² + a_z² before any float work.
inline float accel_pitch_scaled(const RawSample& s, const AtanCoefficients& k) {
  const int16_t ax = s.accel[0];
  const uint32_t y2 = static_cast<uint32_t>(static_cast<int32_t>(ax) * ax);
  const uint32_t x2 = static_cast<uint32_t>(static_cast<int32_t>(s.accel[1]) * s.accel[1]) +
                      static_cast<uint32_t>(static_cast<int32_t>(s.accel[2]) * s.accel[2]);
  const bool swapped = y2 > x2;  // |θ| > 45°
  const uint32_t p = swapped ? x2 : y2;
  const uint32_t q = swapped ? y2 : x2;
  if (q == 0) return 0.0f;  // no reading at all
  const float abs_y = static_cast<float>(ax < 0 ? -static_cast<int32_t>(ax) : static_cast<int32_t>(ax));
  const float x = sqrt_f(static_cast<float>(x2));
  float r = swapped ? atan_folded(x, abs_y, atan_sector(p, q), k)
                    : atan_folded(abs_y, x, atan_sector(p, q), k);
  if (swapped) r = k.q90 - r;
  return ax > 0 ? -r : r;  // the sign of y = −a_x
}

/// Pitch angle from gravity [°]: atan(−a_x/√(a_y² + a_z²)). The ratio does not depend on the
/// accelerometer scale, so it is computed from the raw counts: squares exactly in 32-bit
/// integers, one square root, one fast arctangent (error ≤ 2e-5°, fast_math.h).
inline float accel_pitch_deg(const RawSample& s) {
  const AtanCoefficients k = atan_coefficients(1.0f);
  return accel_pitch_scaled(s, k);
}

}  // namespace mpu6050
}  // namespace embedded
}  // namespace quadlab

#endif  // QUADLAB_EMBEDDED_MPU6050_H
