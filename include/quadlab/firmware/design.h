// What the rig's firmware needs from a controller design, in SI units, and its translation to the
// embedded law's parameters (embedded/quadlab_embedded/control_law.h) and to the Timer1 plan of
// the generated sketch (firmware/sketch/esc_timer1.h).
//
// Law (thesis 000, App. B, generalised with an optional integrator):
//   δ_i = base_i − K_i·[θ; ω] − ki_i·z + kr_i·r,   z = ∫(r − θ)dt,   δ_i ← clamp(δ_i, min, max)
// i = motor 4 (pin D3), motor 2 (pin D5); θ [rad], ω [rad/s], r [rad], δ [µs]. Every feedback
// gain, the integrator's included, enters with a minus sign: u = −[K ki]·[x; z] + kr·r, the LQI
// convention of design/lqi.h and the rig study (docs/conventions.md, "Rig firmware law").
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "quadlab_embedded/control_law.h"

namespace quadlab::io {
class ConfigNode;
}

namespace quadlab::firmware {

/// One piece of the piecewise-constant reference: value_rad holds for end_{i−1} < t ≤ end_s.
struct ScheduleSegment {
  double end_s = 0.0;      ///< [s]
  double value_rad = 0.0;  ///< [rad]
};

/// The thesis's experiment (SPEC.md): 0° until 7 s, 25° to 15 s, 0° to 25 s, 25° to 30 s, 0° to
/// 40 s, 25° to 45 s, 0° to 55 s, 25° to 60 s.
std::vector<ScheduleSegment> thesis_schedule();

/// A controller design as the firmware runs it. Rows/indices: 0 = motor 4 (D3), 1 = motor 2 (D5).
struct FirmwareDesign {
  double sample_time_s = 0.01;              ///< Ts [s]
  Eigen::Matrix2d K = Eigen::Matrix2d::Zero();  ///< columns: [µs/rad, µs/(rad/s)]
  Eigen::Vector2d k_ref = Eigen::Vector2d::Zero();  ///< [µs/rad]
  Eigen::Vector2d k_int = Eigen::Vector2d::Zero();  ///< ki [µs/(rad·s)], enters as −ki·z; zero = no integrator
  Eigen::Vector2d base_us{1300.0, 1300.0};  ///< base signal [µs]
  double min_us = 1200.0;                   ///< saturation [µs]
  double max_us = 1400.0;                   ///< saturation, upper limit [µs]
  double filter_alpha = 0.98;               ///< complementary filter weight of the gyro path
  std::vector<ScheduleSegment> schedule = thesis_schedule();  ///< reference schedule the firmware plays
  double arm_time_s = 5.0;                  ///< ESC arming time before the first step [s]
  double arm_pulse_us = 1000.0;             ///< pulse during arming (motors stopped) [µs]
  long serial_baud = 250000;                ///< log baud rate
  std::string origin;                       ///< where the design came from (for the header)
};

/// Timer1 plan of the generated firmware (prescaler 8 at 16 MHz: 0.5 µs ticks).
struct TimingPlan {
  static constexpr double kTicksPerUs = 2.0;  ///< Timer1 ticks per µs (prescaler 8)
  static constexpr double kCpuHz = 16e6;      ///< ATmega328P clock [Hz]
  std::uint16_t sample_ticks = 0;        ///< Ts in ticks (Timer1 period, CTC TOP + 1)
  std::uint8_t frame_ticks = 0;          ///< control periods per ESC frame (⌈20 ms / Ts⌉)
  std::uint16_t pulse_offset_ticks = 0;  ///< pulse start after the tick: Ts − 2·max − 100 µs
  std::uint16_t arm_ticks = 0;           ///< control periods of arming
  std::uint16_t arm_pulse_ticks = 0;     ///< arming pulse width in ticks
  /// ESC frame period [s].
  double frame_period_s() const { return frame_ticks * sample_ticks / (kTicksPerUs * 1e6); }
  /// Pulse start after the tick [s].
  double pulse_offset_s() const { return pulse_offset_ticks / (kTicksPerUs * 1e6); }
};

/// Checks a design and plans its timer. Throws InputError naming the field when:
///  * Ts is not positive, not a whole number of 0.5 µs ticks, or longer than Timer1's 32.7675 ms;
///  * Ts is too short for the two sequential ESC pulses (2·max + 100 µs);
///  * the limits are not 800 ≤ min < max ≤ 2200 µs, the arming pulse is outside 800…2200 µs;
///  * a base signal is not strictly inside (min, max), or the output at the equilibrium of a
///    scheduled reference (θ = r, ω = 0, no integrator) is at or beyond a limit: "the gains
///    saturate at the base signal" — the law would be pinned at its limit;
///  * α is not in [0, 1), a gain is not finite, the schedule is empty, longer than
///    embedded::kMaxScheduleSegments, or its end times do not increase.
TimingPlan plan_timing(const FirmwareDesign& design);

/// The embedded law's parameters: gains per degree (×π/180), limits, ticks per µs, schedule in
/// degrees — everything rounded to float once. Calls plan_timing (same errors).
embedded::ControllerParams controller_params(const FirmwareDesign& design);

/// Reads a plain firmware design file (the fields of FirmwareDesign; docs/firmware.md):
///   sample_time_s, gain_matrix (2×2, with gain_unit: us_per_rad | us_per_deg), reference_gain,
///   integral_gain (optional; enters as −integral_gain·z), base_signal_us (2), saturation_us [min, max], filter_alpha,
///   schedule (list of {until_s, reference_deg}), arm_time_s, arm_pulse_us, serial_baud.
/// Errors name the file, line and key (InputError).
FirmwareDesign design_from_config(const io::ConfigNode& node);

}  // namespace quadlab::firmware
