// quadlab embedded code: the rig's control step — the one law that runs on the ATmega328P and in
// the host software-in-the-loop simulation.
//
// Per step k (t = k·Ts), from one raw MPU6050 sample (thesis 000, App. B, with its typos fixed):
//   ω      = g_y / 131                                        rate [°/s] (1/131 folded into gains)
//   θ_acc  = atan(−a_x/√(a_y² + a_z²))                        [°]
//   θ      = α·(θ + ω·Ts) + (1 − α)·θ_acc                     complementary filter [°]
//   r      = schedule(k·Ts)                                   [°]
//   δ_i    = base_i − K_i1·θ − K_i2·ω + Kr_i·r − Ki_i·z       i = motor 4, motor 2 [µs]
//   δ_i    ← clamp(δ_i, min, max)
//   z      ← z + Ts·(r − θ)   (only when integral gains are set and no output saturated:
//                              conditional integration, the usual anti-windup)
//   pulse_i = round(δ_i · ticks_per_us)                       Timer1 ticks
// The thesis's law is the case Ki = 0 (δ = base − K·x + k1·r, with Kr_i = K_i1). The integrator
// enters with a minus sign like every feedback gain: u = −[K Ki]·[x; z] + Kr·r, the LQI convention
// of design/lqi.h and of the rig study (docs/conventions.md, "Rig firmware law").
// Gains are per degree because the firmware measures degrees; the generator converts the
// design's SI gains once (include/quadlab/firmware/design.h).
//
// The cost is kept low for the 8-bit AVR without changing the result beyond float rounding:
// base_i + Kr_i·r is computed once per schedule segment in reset(), the law runs in timer ticks
// (gains scaled once by the power of two ticks_per_us: exact), the accelerometer angle needs one
// square root, one division and a table arctangent in fixed point (mpu6050.h, fast_math.h) and
// is weighted by 1 − α with one multiplication, the gyro scale 1/131 is folded into the gains,
// the sample time is folded into the integral gains (the state is Σ(r − θ)), and nothing is
// converted for the log inside the step. Integer work is written so that avr-gcc
// needs no bit-by-bit shift loops (floor_ticks).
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
  float k_int_us_per_deg_s[2];        ///< Ki_i [µs/(°·s)], enters as −Ki_i·z; both 0 = no integrator
  float min_us;                       ///< lower saturation limit [µs]
  float max_us;                       ///< upper saturation limit [µs]
  float ticks_per_us;                 ///< output timer ticks per µs (2 at 16 MHz / 8); a power of two
  Schedule schedule;                  ///< reference schedule
};

/// What one step produced (also what the serial log prints).
struct StepOutput {
  uint32_t step;         ///< k
  float reference_deg;   ///< r [°]
  float pwm_ticks_plus_half[2];  ///< saturated δ_4, δ_2 [timer ticks] + 0.5 (before rounding down)
  uint16_t pulse_ticks[2];  ///< the same rounded to whole ticks (what the ESC output sends)
  int16_t gyro_raw;      ///< g_y [LSB]; ω = rate_deg_s()
  float angle_deg;       ///< filtered θ [°]
  bool saturated;        ///< either output was clamped
  /// δ_i [µs] (exact: ticks_per_us is a power of two).
  float pwm_us(uint8_t i, float ticks_per_us) const {
    return (pwm_ticks_plus_half[i] - 0.5f) / ticks_per_us;
  }
  /// ω [°/s].
  float rate_deg_s() const { return mpu6050::gyro_deg_s(gyro_raw); }
  /// k·Ts [s].
  float time_s(float sample_time_s) const { return static_cast<float>(step) * sample_time_s; }
};

class RigController {
 public:
  /// Starts at step 0 with θ = 0 and z = 0. `params` must outlive the controller.
  void reset(const ControllerParams* params) {
    p_ = params;
    filter_.reset(params->filter_alpha, params->sample_time_s, 0.0f);
    schedule_.reset(&params->schedule, params->sample_time_s);
    step_ = 0;
    error_sum_deg_ = 0.0f;
    has_integrator_ = params->k_int_us_per_deg_s[0] != 0.0f || params->k_int_us_per_deg_s[1] != 0.0f;
    scale_ = params->ticks_per_us;
    for (uint8_t i = 0; i < 2; ++i) {
      k_angle_ticks_[i] = scale_ * params->k_angle_us_per_deg[i];
      k_rate_ticks_[i] = scale_ * params->k_rate_us_per_deg_s[i] * (1.0f / mpu6050::kGyroLsbPerDegS);
      // Ts folded into the integral gain: the state is Σ(r − θ) and z = Ts·Σ(r − θ).
      k_int_ticks_[i] = scale_ * params->k_int_us_per_deg_s[i] * params->sample_time_s;
    }
    // Proportional rows (K_2· = ρ·K_1·, also for Ki): every design on this rig's single-column
    // input matrix has them (pole placement with the pseudo-inverse, LQR/LQI with diagonal R);
    // ρ·v then saves a multiplication and an addition per step. The rows must agree to 1e-6
    // relative, so the result differs from the two-row law by float rounding only.
    rank_one_ = false;
    if (params->k_angle_us_per_deg[0] != 0.0f) {
      ratio_ = params->k_angle_us_per_deg[1] / params->k_angle_us_per_deg[0];
      rank_one_ = proportional(params->k_rate_us_per_deg_s, ratio_) &&
                  proportional(params->k_int_us_per_deg_s, ratio_);
    }
    min_ticks_ = scale_ * params->min_us;
    max_ticks_ = scale_ * params->max_us;
    min_rounded_ = min_ticks_ + 0.5f;
    max_rounded_ = max_ticks_ + 0.5f;
    min_ticks_int_ = static_cast<uint16_t>(min_rounded_);
    max_ticks_int_ = static_cast<uint16_t>(max_rounded_);
    min_rounded_bits_ = static_cast<int32_t>(float_bits(min_rounded_));
    max_rounded_bits_ = static_cast<int32_t>(float_bits(max_rounded_));
    accel_weight_ = filter_.one_minus_alpha() * (1.0f / static_cast<float>(kQ18PerDeg));  // exact
    // base_i + Kr_i·r for every segment, once (in ticks, + 0.5 for the rounding below).
    for (uint8_t k = 0; k < params->schedule.count; ++k) {
      const float r = params->schedule.segments[k].value_deg;
      for (uint8_t i = 0; i < 2; ++i) {
        segment_offsets_[k][i] = scale_ * (params->base_us[i] + params->k_ref_us_per_deg[i] * r) + 0.5f;
      }
    }
    bool changed = false;
    schedule_.at_step(0, &changed);
    offset_ticks_[0] = segment_offsets_[schedule_.index()][0];
    offset_ticks_[1] = segment_offsets_[schedule_.index()][1];
  }

  /// One control step with the sample read at time k·Ts; advances k.
  void step(const mpu6050::RawSample& s, StepOutput* out) {
    // The gyro scale 1/131 is folded into the filter's and the law's rate gains (reset()), so the
    // raw count is used directly; the rate in °/s is computed for the log only (rate_deg_s()).
    const float gyro = static_cast<float>(s.gyro[1]);
    // The accelerometer angle comes in 2^-18° units (fixed point, mpu6050.h) and is weighted by
    // 1 − α with the unit folded in: one conversion and one multiplication.
    const float weighted_accel = static_cast<float>(mpu6050::accel_pitch_q18(s)) * accel_weight_;
    const float angle = filter_.update_scaled(gyro, weighted_accel);
    bool changed = false;
    const float r = schedule_.at_step(step_, &changed);
    if (changed) {
      const uint8_t seg = schedule_.index();
      offset_ticks_[0] = segment_offsets_[seg][0];
      offset_ticks_[1] = segment_offsets_[seg][1];
    }
    // The law runs in timer ticks: every µs quantity was scaled once by ticks_per_us, a power of
    // two, so the result is the law in µs followed by an exact scaling. Saturation compares the
    // rounded tick counts as integers (cheap on the AVR); the unrounded value is clamped with it.
    // offset_ticks_ includes the +0.5 of rounding: rounded = u + 0.5, ticks = ⌊u + 0.5⌋ inside
    // the limits. With proportional gain rows (rank_one_) motor 2's feedback is ρ times motor 4's.
    float v4 = -(k_angle_ticks_[0] * angle + k_rate_ticks_[0] * gyro);
    if (has_integrator_) v4 -= k_int_ticks_[0] * error_sum_deg_;
    float v2;
    if (rank_one_) {
      v2 = ratio_ * v4;
    } else {
      v2 = -(k_angle_ticks_[1] * angle + k_rate_ticks_[1] * gyro);
      if (has_integrator_) v2 -= k_int_ticks_[1] * error_sum_deg_;
    }
    const bool sat4 = clamp_output(0, offset_ticks_[0] + v4, out);
    const bool sat2 = clamp_output(1, offset_ticks_[1] + v2, out);
    const bool saturated = sat4 || sat2;
    if (has_integrator_ && !saturated) error_sum_deg_ += r - angle;
    out->step = step_;
    out->reference_deg = r;
    out->gyro_raw = s.gyro[1];
    out->angle_deg = angle;
    out->saturated = saturated;
    ++step_;
  }

  uint32_t step_index() const { return step_; }
  float angle_deg() const { return filter_.angle_deg(); }
  /// z = Ts·Σ(r − θ) [°·s] (the law keeps the sum and has Ts in its integral gains).
  float integral_deg_s() const { return p_->sample_time_s * error_sum_deg_; }

 private:
  // Clamps `rounded` (δ_i in ticks + 0.5) to the limits and writes motor i's outputs; returns
  // whether it saturated. The limits are positive, so the comparisons can use the bit patterns
  // as signed integers (a negative value is a negative integer, below every positive limit).
  bool clamp_output(uint8_t i, float rounded, StepOutput* out) const {
    const int32_t bits = static_cast<int32_t>(float_bits(rounded));
    bool saturated = true;
    if (bits < min_rounded_bits_) {
      rounded = min_rounded_;
      out->pulse_ticks[i] = min_ticks_int_;
    } else if (bits > max_rounded_bits_) {
      rounded = max_rounded_;
      out->pulse_ticks[i] = max_ticks_int_;
    } else {
      out->pulse_ticks[i] = floor_ticks(static_cast<uint32_t>(bits), rounded);
      saturated = false;
    }
    out->pwm_ticks_plus_half[i] = rounded;
    return saturated;
  }

  // |k[1] − ρ·k[0]| ≤ 1e-6·max(|k[0]|, |k[1]|)
  static bool proportional(const float (&k)[2], float rho) {
    const float d = abs_f(k[1] - rho * k[0]);
    const float m = abs_f(k[0]) > abs_f(k[1]) ? abs_f(k[0]) : abs_f(k[1]);
    return d <= 1e-6f * m;
  }
  // ⌊v⌋ for a float v in [1, 65536) with bit pattern `bits`. For 2048 ≤ v < 4096 (pulses of
  // 1024…2048 µs at 2 ticks/µs, the usual ESC range) the exponent is 11 and the integer part is
  // the top 12 bits of the 24-bit significand: a constant shift instead of a float conversion.
  // The shifts are written as whole-byte moves plus a 4-bit shift: avr-gcc -Os compiles a 32-bit
  // shift by 12 or 23 into a loop of 12 or 23 single-bit shifts (≈ 250 cycles for both outputs).
  static uint16_t floor_ticks(uint32_t bits, float v) {
    if ((bits & 0x7F800000u) == (static_cast<uint32_t>(127u + 11u) << 23)) {  // exponent 11
      const uint16_t mid = static_cast<uint16_t>(bits >> 8);  // significand bits 8…23
      return static_cast<uint16_t>(((mid >> 4) & 0x7FFu) | 0x800u);
    }
    return static_cast<uint16_t>(v);
  }

  const ControllerParams* p_ = 0;
  ComplementaryFilter filter_;
  ScheduleCursor schedule_;
  uint32_t step_ = 0;
  float accel_weight_ = 0.0f;  // (1 − α) per 2^-18° of accelerometer angle
  float segment_offsets_[kMaxScheduleSegments][2] = {};
  float scale_ = 2.0f;  // ticks per µs
  float offset_ticks_[2] = {0.0f, 0.0f};
  float k_angle_ticks_[2] = {0.0f, 0.0f};
  float k_rate_ticks_[2] = {0.0f, 0.0f};
  float k_int_ticks_[2] = {0.0f, 0.0f};
  float min_ticks_ = 0.0f;
  float max_ticks_ = 0.0f;
  float min_rounded_ = 0.0f;  // limits + 0.5, in the units of `rounded`
  float max_rounded_ = 0.0f;
  int32_t min_rounded_bits_ = 0;  // their bit patterns
  int32_t max_rounded_bits_ = 0;
  uint16_t min_ticks_int_ = 0;  // ⌊limit + 0.5⌋ [ticks]
  uint16_t max_ticks_int_ = 0;
  float error_sum_deg_ = 0.0f;  // Σ(r − θ) over the unsaturated steps [°]
  bool has_integrator_ = false;
  bool rank_one_ = false;  // motor 2's feedback = ratio_ × motor 4's
  float ratio_ = 0.0f;
};

}  // namespace embedded
}  // namespace quadlab

#endif  // QUADLAB_EMBEDDED_CONTROL_LAW_H
