// quadlab embedded code: the complementary filter of the rig's firmware (thesis 000, App. B):
//   θ[k] = α·(θ[k−1] + ω[k]·Δt) + (1 − α)·θ_acc[k]          α = 0.98 in the thesis
// with ω the gyro rate [°/s], θ_acc the accelerometer angle [°] and Δt the sample time [s].
// Low frequencies come from the accelerometer, high frequencies from the integrated gyro; the
// crossover time constant is α·Δt/(1 − α) (0.49 s at Δt = 10 ms).
#ifndef QUADLAB_EMBEDDED_COMPLEMENTARY_FILTER_H
#define QUADLAB_EMBEDDED_COMPLEMENTARY_FILTER_H

#include "portability.h"

namespace quadlab {
namespace embedded {

class ComplementaryFilter {
 public:
  /// alpha in [0, 1], dt_s > 0 [s]; the angle starts at initial_deg (the thesis starts at 0).
  void reset(float alpha, float dt_s, float initial_deg = 0.0f) {
    alpha_ = alpha;
    one_minus_alpha_ = 1.0f - alpha;
    dt_s_ = dt_s;
    alpha_dt_per_lsb_ = alpha * dt_s * (1.0f / 131.0f);
    angle_deg_ = initial_deg;
  }
  /// One update with the gyro rate [°/s] and the accelerometer angle [°]; returns the angle [°].
  float update(float rate_deg_s, float accel_angle_deg) {
    angle_deg_ = alpha_ * (angle_deg_ + rate_deg_s * dt_s_) + one_minus_alpha_ * accel_angle_deg;
    return angle_deg_;
  }
  /// The same update with the rate as a raw gyro count (131 LSB per °/s) and the accelerometer
  /// angle already multiplied by 1 − α [°] (α·Δt/131 is folded into a constant in reset()).
  float update_scaled(float gyro_lsb, float weighted_accel_angle_deg) {
    angle_deg_ = alpha_ * angle_deg_ + alpha_dt_per_lsb_ * gyro_lsb + weighted_accel_angle_deg;
    return angle_deg_;
  }
  float one_minus_alpha() const { return one_minus_alpha_; }
  float angle_deg() const { return angle_deg_; }

 private:
  float alpha_ = 0.98f;
  float one_minus_alpha_ = 0.02f;
  float dt_s_ = 0.01f;
  float alpha_dt_per_lsb_ = 0.98f * 0.01f / 131.0f;
  float angle_deg_ = 0.0f;
};

}  // namespace embedded
}  // namespace quadlab

#endif  // QUADLAB_EMBEDDED_COMPLEMENTARY_FILTER_H
