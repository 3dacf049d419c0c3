// quadlab embedded code: the rig's control step — the one law that runs on the ATmega328P and in
// the host software-in-the-loop simulation.
//
// Per step k (t = k·Ts), from one raw MPU6050 sample (thesis 000, App. B, with its typos fixed):
//   ω      = g_y / 131                                        rate [°/s]
//   θ_acc  = atan(−a_x/√(a_y² + a_z²))                        [°]
//   θ      = α·(θ + ω·Ts) + (1 − α)·θ_acc                     complementary filter [°]
//   r      = schedule(k·Ts)                                   [°]
//   δ_i    = base_i − K_i1·θ − K_i2·ω + Kr_i·r + Ki_i·z       i = motor 4, motor 2 [µs]
//   δ_i    ← clamp(δ_i, min, max)
//   z      ← z + Ts·(r − θ)   (only when integral gains are set and no output saturated:
//                              conditional integration, the usual anti-windup)
//   pulse_i = round(δ_i · ticks_per_us)                       Timer1 ticks
// The thesis's law is the case Ki = 0 (δ = base − K·x + k1·r, with Kr_i = K_i1).
// Gains are per degree because the firmware measures degrees; the generator converts the
// design's SI gains once (include/quadlab/firmware/design.h).
//
// The cost is kept low for the 8-bit AVR without changing the result beyond float rounding:
// base_i + Kr_i·r is recomputed only when the reference changes, the accelerometer angle needs one
// square root and one division (fast_math.h), and no value is converted to SI units on the way.
#ifndef QUADLAB_EMBEDDED_CONTROL_LAW_H
#define QUADLAB_EMBEDDED_CONTROL_LAW_H

#include "complementary_filter.h"
#include "mpu6050.h"
#include "portability.h"
#include "reference_schedule.h"

namespace quadlab {
namespace embedded {

/// Index of each motor in the arrays below.
const uint8_t kMotor4 = 0;  ///< pin D3
const uint8_t kMotor2 = 1;  ///< pin D5

/// Everything the law needs; the firmware's generated header defines one constant of this type.
struct ControllerParams {
  float sample_time_s;                ///< Ts [s]
  float filter_alpha;                 ///< α of the complementary filter (0.98)
  float base_us[2];                   ///< base signal of each motor [µs]
  float k_angle_us_per_deg[2];        ///< K_i1 [µs/°]
  float k_rate_us_per_deg_s[2];       ///< K_i2 [µs/(°/s)]
  float k_ref_us_per_deg[2];          ///< Kr_i [µs/°]
  float k_int_us_per_deg_s[2];        ///< Ki_i [µs/(°·s)]; both 0 = no integrator
  float min_us;                       ///< lower saturation limit [µs]
  float max_us;                       ///< upper saturation limit [µs]
  float ticks_per_us;                 ///< output timer ticks per µs (2 at 16 MHz / 8)
  Schedule schedule;                  ///< reference schedule
};

/// What one step produced (also what the serial log prints).
struct StepOutput {
  float time_s;          ///< k·Ts [s]
  float reference_deg;   ///< r [°]
  float pwm_us[2];       ///< saturated δ_4, δ_2 [µs]
  uint16_t pulse_ticks[2];  ///< the same in timer ticks, rounded
  float rate_deg_s;      ///< ω [°/s]
  float angle_deg;       ///< filtered θ [°]
  bool saturated;        ///< either output was clamped
};

class RigController {
 public:
  /// Starts at step 0 with θ = 0 and z = 0. `params` must outlive the controller.
  void reset(const ControllerParams* params) {
    p_ = params;
    filter_.reset(params->filter_alpha, params->sample_time_s, 0.0f);
    schedule_.reset(&params->schedule, params->sample_time_s);
    step_ = 0;
    integral_deg_s_ = 0.0f;
    has_integrator_ = params->k_int_us_per_deg_s[0] != 0.0f || params->k_int_us_per_deg_s[1] != 0.0f;
    bool changed = false;
    reference_deg_ = schedule_.at_step(0, &changed);
    update_offsets();
  }

  /// One control step with the sample read at time k·Ts; advances k.
  void step(const mpu6050::RawSample& s, StepOutput* out) {
    const ControllerParams& p = *p_;
    const float rate = mpu6050::gyro_deg_s(s.gyro[1]);
    const float angle = filter_.update(rate, mpu6050::accel_pitch_deg(s));
    bool changed = false;
    const float r = schedule_.at_step(step_, &changed);
    if (changed) {
      reference_deg_ = r;
      update_offsets();
    }
    bool saturated = false;
    for (uint8_t i = 0; i < 2; ++i) {
      float u = offset_us_[i] - p.k_angle_us_per_deg[i] * angle - p.k_rate_us_per_deg_s[i] * rate;
      if (has_integrator_) u += p.k_int_us_per_deg_s[i] * integral_deg_s_;
      if (u < p.min_us) {
        u = p.min_us;
        saturated = true;
      } else if (u > p.max_us) {
        u = p.max_us;
        saturated = true;
      }
      out->pwm_us[i] = u;
      out->pulse_ticks[i] = static_cast<uint16_t>(u * p.ticks_per_us + 0.5f);
    }
    if (has_integrator_ && !saturated) integral_deg_s_ += p.sample_time_s * (r - angle);
    out->time_s = static_cast<float>(step_) * p.sample_time_s;
    out->reference_deg = r;
    out->rate_deg_s = rate;
    out->angle_deg = angle;
    out->saturated = saturated;
    ++step_;
  }

  uint32_t step_index() const { return step_; }
  float angle_deg() const { return filter_.angle_deg(); }
  float integral_deg_s() const { return integral_deg_s_; }

 private:
  void update_offsets() {
    for (uint8_t i = 0; i < 2; ++i) {
      offset_us_[i] = p_->base_us[i] + p_->k_ref_us_per_deg[i] * reference_deg_;
    }
  }

  const ControllerParams* p_ = 0;
  ComplementaryFilter filter_;
  ScheduleCursor schedule_;
  uint32_t step_ = 0;
  float reference_deg_ = 0.0f;
  float offset_us_[2] = {0.0f, 0.0f};
  float integral_deg_s_ = 0.0f;
  bool has_integrator_ = false;
};

}  // namespace embedded
}  // namespace quadlab

#endif  // QUADLAB_EMBEDDED_CONTROL_LAW_H
