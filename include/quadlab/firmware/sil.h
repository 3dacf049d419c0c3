// Software-in-the-loop: the firmware's control step (embedded/quadlab_embedded, float) run on the
// host against the rig plant with the firmware's exact timing, and the same loop with an
// independent double-precision reference law — the two yardsticks of the processor-in-the-loop
// run (pil/).
//
// Timing model (the generated firmware, firmware/sketch/esc_timer1.h; t = 0 at step 0):
//   step k at t_k = k·Ts: the sensor is read at t_k + sensor_delay_s, the law runs;
//   if (arm_ticks + k) is a multiple of frame_ticks an ESC frame starts: D3 high at
//   t_k + pulse_offset for w4, then D5 for w2; an ESC takes a new width at its falling edge;
//   before the first frame both ESCs hold the base signal (the rig is released at t = 0).
#pragma once

#include <string>
#include <vector>

#include "quadlab/firmware/design.h"
#include "quadlab/firmware/plant.h"

namespace quadlab::firmware {

/// One row per control step (the serial log's columns, plus the plant's true angle).
struct LoopResponse {
  std::vector<double> time_s;           ///< control step instants [s]
  std::vector<double> reference_deg;    ///< reference r [deg]
  std::vector<double> pwm4_us;          ///< signal of motor 4 (D3) [µs]
  std::vector<double> pwm2_us;          ///< signal of motor 2 (D5) [µs]
  std::vector<double> rate_deg_s;       ///< the firmware's gyro rate
  std::vector<double> angle_est_deg;    ///< the firmware's filtered angle
  std::vector<double> angle_deg;        ///< the plant's angle at the sample instant
  std::size_t size() const { return time_s.size(); }  ///< number of rows
};

/// Which implementation of the control law the software-in-the-loop run uses.
enum class LawPrecision {
  kFloatEmbedded,    ///< embedded::RigController, float (what the MCU runs)
  kDoubleReference,  ///< the same equations in double with `std::atan2` and `std::sqrt`
};

/// Settings of simulate_sil().
struct SilOptions {
  double duration_s = 60.0;       ///< simulated time from step 0 [s]
  double sensor_delay_s = 0.0;    ///< sensor read instant after the tick [s]
  double max_step_s = 5e-4;       ///< RK4 substep [s]
  LawPrecision precision = LawPrecision::kFloatEmbedded;  ///< float law (as on the MCU) or double
};

/// Runs ⌊duration/Ts⌋ + 1 steps. Throws InputError from plan_timing.
LoopResponse simulate_sil(const FirmwareDesign& design, const RigPlant& plant,
                          const SilOptions& options = {});

/// RMS of a − b over the first min(|a|, |b|) samples (NaN if none).
double rms_difference(const std::vector<double>& a, const std::vector<double>& b);

/// Step metrics of a sampled response y(t) to a reference step y0 → y_final at t_step (SPEC.md
/// definitions): rise 10–90 % [s], overshoot [%], settling into ±2 % (last exit, interpolated) [s],
/// peak value and its time [s]; times relative to t_step. Uses the samples with t_step ≤ t < t_end.
struct StepMetrics {
  double rise_time_s = 0;        ///< 10–90 % rise time [s]
  double overshoot_percent = 0;  ///< overshoot [% of the step]
  double settling_time_s = 0;    ///< last exit from the ±2 % band [s]
  double peak = 0;               ///< peak value (unit of y)
  double peak_time_s = 0;        ///< time of the peak [s]
  double final_value = 0;  ///< the reference after the step
};
/// Computes the StepMetrics of y(t) (see the struct); the rise time is NaN if 10 % or 90 % is never
/// crossed. Throws InputError for a zero-height step or fewer than two samples in the window.
StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y, double t_step,
                         double t_end, double y0, double y_final);

/// The log as the firmware prints it: "time_s\tr\tPWM_4\tPWM_2\tgyro_rate\tangle" lines.
std::string format_log(const LoopResponse& r);

}  // namespace quadlab::firmware
