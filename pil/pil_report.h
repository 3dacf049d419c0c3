// The figures of a processor-in-the-loop run (what `quadlab pil` prints), and the checks that turn
// a firmware that cannot keep its period into an error.
#pragma once

#include <optional>

#include "quadlab/firmware/sil.h"
#include "simavr_pil.h"

namespace quadlab::pil {

struct PilReport {
  double cycles_per_step_mean = 0, cycles_per_step_max = 0;  ///< control step (D8) [cycles]
  double busy_cycles_max = 0;        ///< sensor read + step + log (D9) [cycles]
  double loop_period_s = 0;          ///< mean D9 rise-to-rise interval [s]
  double loop_jitter_s = 0;          ///< max |interval − mean| [s]
  double loop_period_std_s = 0;      ///< standard deviation of the intervals [s]
  std::uint64_t flash_bytes = 0, ram_bytes = 0;
  double rms_vs_sil_deg = 0;         ///< plant angle, PIL vs host float SIL, RMS over the run [°]
  double rms_sil_vs_double_deg = 0;  ///< host float SIL vs the double reference law [°]
  double max_abs_vs_sil_deg = 0;     ///< plant angle, PIL vs SIL, max |difference| [°]
  double pwm_max_abs_vs_sil_us = 0;  ///< logged PWM vs the SIL's, max |difference| [µs]
  std::size_t steps = 0;
  std::optional<firmware::StepMetrics> stepinfo;  ///< first reference step within the run
  double stepinfo_time_s = 0;        ///< when that step starts
  firmware::LoopResponse sil;        ///< the host float run it was compared with
};

/// Summarises a run and compares it with the host float SIL (same design, plant, timing and the
/// measured sensor delay) and with the double-precision reference law.
/// Throws InputError when the firmware cannot keep its sample time: a period's work (D9 high)
/// longer than Ts ("period not met"), or not finished when the ESC pulses start.
PilReport evaluate(const PilResult& run, const firmware::FirmwareDesign& design,
                   const firmware::RigPlant& plant);

}  // namespace quadlab::pil
