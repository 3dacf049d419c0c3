#include "pil_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "quadlab/core/error.h"

namespace quadlab::pil {

PilReport evaluate(const PilResult& run, const firmware::FirmwareDesign& design,
                   const firmware::RigPlant& plant) {
  constexpr double kCpuHz = firmware::TimingPlan::kCpuHz;
  const firmware::TimingPlan plan = firmware::plan_timing(design);
  PilReport rep;
  rep.flash_bytes = run.flash_bytes;
  rep.ram_bytes = run.ram_bytes;
  rep.steps = run.response.size();
  if (run.step_cycles.empty()) throw InputError("pil: the run has no control steps");
  const auto& sc = run.step_cycles;
  rep.cycles_per_step_mean = std::accumulate(sc.begin(), sc.end(), 0.0) / static_cast<double>(sc.size());
  rep.cycles_per_step_max = static_cast<double>(*std::max_element(sc.begin(), sc.end()));
  if (!run.busy_cycles.empty()) {
    rep.busy_cycles_max = static_cast<double>(*std::max_element(run.busy_cycles.begin(), run.busy_cycles.end()));
  }
  const double period_cycles = design.sample_time_s * kCpuHz;
  if (rep.busy_cycles_max > period_cycles) {
    throw InputError(fmt::format(
        "sample time not met: one period's work (sensor read, control step, log) took up to {:.0f} "
        "cycles = {:.3f} ms, longer than Ts = {} ms; lengthen the sample time or shorten the log "
        "(serial_baud {})",
        rep.busy_cycles_max, rep.busy_cycles_max / kCpuHz * 1e3, design.sample_time_s * 1e3,
        design.serial_baud));
  }
  if (rep.busy_cycles_max / kCpuHz > plan.pulse_offset_s()) {
    throw InputError(fmt::format(
        "sample time not met: one period's work took up to {:.3f} ms and does not finish before "
        "the ESC pulses start {:.3f} ms into the period",
        rep.busy_cycles_max / kCpuHz * 1e3, plan.pulse_offset_s() * 1e3));
  }
  if (!run.period_s.empty()) {
    const auto& p = run.period_s;
    rep.loop_period_s = std::accumulate(p.begin(), p.end(), 0.0) / static_cast<double>(p.size());
    double var = 0.0;
    for (double v : p) {
      rep.loop_jitter_s = std::max(rep.loop_jitter_s, std::abs(v - rep.loop_period_s));
      var += (v - rep.loop_period_s) * (v - rep.loop_period_s);
    }
    rep.loop_period_std_s = std::sqrt(var / static_cast<double>(p.size()));
  }
  // The host runs over the same steps.
  firmware::SilOptions o;
  o.duration_s = (static_cast<double>(rep.steps) - 0.5) * design.sample_time_s;
  o.sensor_delay_s = std::clamp(run.sensor_delay_s, 0.0, 0.999 * design.sample_time_s);
  rep.sil = firmware::simulate_sil(design, plant, o);
  o.precision = firmware::LawPrecision::kDoubleReference;
  const firmware::LoopResponse dbl = firmware::simulate_sil(design, plant, o);
  rep.rms_vs_sil_deg = firmware::rms_difference(run.response.angle_deg, rep.sil.angle_deg);
  rep.rms_sil_vs_double_deg = firmware::rms_difference(rep.sil.angle_deg, dbl.angle_deg);
  const std::size_t n = std::min(run.response.size(), rep.sil.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (i < run.response.angle_deg.size()) {
      rep.max_abs_vs_sil_deg = std::max(rep.max_abs_vs_sil_deg, std::abs(run.response.angle_deg[i] - rep.sil.angle_deg[i]));
    }
    rep.pwm_max_abs_vs_sil_us = std::max({rep.pwm_max_abs_vs_sil_us, std::abs(run.response.pwm4_us[i] - rep.sil.pwm4_us[i]),
                                          std::abs(run.response.pwm2_us[i] - rep.sil.pwm2_us[i])});
  }
  // The first reference step that lies inside the run.
  const auto& s = design.schedule;
  const double t_last = run.response.time_s.empty() ? 0.0 : run.response.time_s.back();
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    if (s[i + 1].value_rad == s[i].value_rad) continue;
    const double t0 = s[i].end_s;
    const double t1 = s[i + 1].end_s;
    if (t1 > t_last + 1e-9) break;
    constexpr double kDeg = 180.0 / 3.14159265358979323846;
    rep.stepinfo = firmware::step_metrics(run.response.time_s, run.response.angle_deg, t0, t1,
                                          s[i].value_rad * kDeg, s[i + 1].value_rad * kDeg);
    rep.stepinfo_time_s = t0;
    break;
  }
  return rep;
}

}  // namespace quadlab::pil
