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

/// Pitch angle from gravity atan(−a_x/√(a_y² + a_z²)) in units of 2^-18 degree (kQ18PerDeg),
/// from the raw counts (the ratio does not depend on the accelerometer scale). The squares are
/// exact in 32-bit integers; a_x² > a_y² + a_z² (|θ| > 45°) swaps the ratio so that it is ≤ 1
/// (θ = 90° − atan of the inverse); then one float square root, one float division and the
/// table arctangent (fast_math.h). a_x = 0 gives 0 exactly (also for a reading of all zeros).
/// Error ≤ 1.4e-5° against the exact angle of the counts: 9.1e-6° from the table and the fixed
/// point, 4.3e-6° from the float ratio (√ of a rounded 31-bit integer, the √ and the division
/// each rounded once: relative 1.5e-7, times z/(1 + z²) ≤ 1/2 rad).
inline int32_t accel_pitch_q18(const RawSample& s) {
  const int16_t ax = s.accel[0];
  const uint32_t y2 = static_cast<uint32_t>(static_cast<int32_t>(ax) * ax);
  if (y2 == 0) return 0;
  const uint32_t x2 = static_cast<uint32_t>(static_cast<int32_t>(s.accel[1]) * s.accel[1]) +
                      static_cast<uint32_t>(static_cast<int32_t>(s.accel[2]) * s.accel[2]);
  const float abs_y = static_cast<float>(ax < 0 ? -static_cast<int32_t>(ax) : static_cast<int32_t>(ax));
  const float x = sqrt_f(static_cast<float>(x2));
  // Rounding is monotonic and √ correctly rounded, so the float ratio is ≤ 1 as the exact one.
  const bool swapped = y2 > x2;
  int32_t t = atan_q18(unit_to_q26(swapped ? x / abs_y : abs_y / x));
  if (swapped) t = kQ18Per90Deg - t;
  return ax > 0 ? -t : t;  // the sign of y = −a_x
}

/// Pitch angle from gravity [°]: accel_pitch_q18 as a float (error ≤ 1.4e-5° plus the float
/// rounding of the result, ≤ 3.8e-6° below 90°).
inline float accel_pitch_deg(const RawSample& s) {
  return static_cast<float>(accel_pitch_q18(s)) * (1.0f / static_cast<float>(kQ18PerDeg));
}

}  // namespace mpu6050
}  // namespace embedded
}  // namespace quadlab

#endif  // QUADLAB_EMBEDDED_MPU6050_H
