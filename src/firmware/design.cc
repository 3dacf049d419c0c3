#include "quadlab/firmware/design.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "quadlab/core/error.h"
#include "quadlab/io/config.h"

namespace quadlab::firmware {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

void require_finite_gains(const FirmwareDesign& d) {
  const auto finite = [](const auto& m) { return m.allFinite(); };
  if (!finite(d.K) || !finite(d.k_ref) || !finite(d.k_int) || !finite(d.base_us)) {
    throw InputError("firmware design: gains and base signals must be finite numbers");
  }
}

}  // namespace

std::vector<ScheduleSegment> thesis_schedule() {
  const double r = 25.0 * kRadPerDeg;
  return {{7.0, 0.0}, {15.0, r},  {25.0, 0.0}, {30.0, r},
          {40.0, 0.0}, {45.0, r}, {55.0, 0.0}, {60.0, r}};
}

TimingPlan plan_timing(const FirmwareDesign& d) {
  require_finite_gains(d);
  if (!(d.sample_time_s > 0.0) || !std::isfinite(d.sample_time_s)) {
    throw InputError(fmt::format("firmware design: sample_time_s must be positive, got {}",
                                 d.sample_time_s));
  }
  const double ticks = d.sample_time_s * 1e6 * TimingPlan::kTicksPerUs;
  if (std::abs(ticks - std::round(ticks)) > 1e-6 * ticks) {
    throw InputError(fmt::format(
        "firmware design: sample_time_s = {} s is not a whole number of Timer1 ticks (0.5 µs)",
        d.sample_time_s));
  }
  if (std::round(ticks) > 65535.0) {
    throw InputError(fmt::format(
        "firmware design: sample_time_s = {} s is longer than Timer1's period at prescaler 8 "
        "(32.7675 ms); the firmware cannot time it",
        d.sample_time_s));
  }
  if (!(d.min_us >= 800.0 && d.min_us < d.max_us && d.max_us <= 2200.0)) {
    throw InputError(fmt::format(
        "firmware design: saturation limits must satisfy 800 ≤ min < max ≤ 2200 µs, got [{}, {}]",
        d.min_us, d.max_us));
  }
  if (!(d.arm_pulse_us >= 800.0 && d.arm_pulse_us <= 2200.0)) {
    throw InputError(fmt::format("firmware design: arm_pulse_us must be in [800, 2200] µs, got {}",
                                 d.arm_pulse_us));
  }
  if (!(d.arm_time_s >= 0.0 && d.arm_time_s <= 60.0)) {
    throw InputError(
        fmt::format("firmware design: arm_time_s must be in [0, 60] s, got {}", d.arm_time_s));
  }
  if (!(d.filter_alpha >= 0.0 && d.filter_alpha < 1.0)) {
    throw InputError(
        fmt::format("firmware design: filter_alpha must be in [0, 1), got {}", d.filter_alpha));
  }
  if (d.schedule.empty() || d.schedule.size() > embedded::kMaxScheduleSegments) {
    throw InputError(fmt::format("firmware design: the schedule needs 1 to {} segments, got {}",
                                 int(embedded::kMaxScheduleSegments), d.schedule.size()));
  }
  for (std::size_t i = 0; i < d.schedule.size(); ++i) {
    const auto& s = d.schedule[i];
    if (!std::isfinite(s.end_s) || !std::isfinite(s.value_rad) || s.end_s < 0.0 ||
        (i > 0 && !(s.end_s > d.schedule[i - 1].end_s))) {
      throw InputError(fmt::format(
          "firmware design: schedule[{}]: end times must be finite, ≥ 0 and increasing", i));
    }
  }
  if (d.serial_baud < 9600 || d.serial_baud > 2000000) {
    throw InputError(fmt::format("firmware design: serial_baud {} is out of range", d.serial_baud));
  }
  // The equilibrium outputs must lie strictly inside the limits, or the law is pinned there.
  for (int i = 0; i < 2; ++i) {
    const char* motor = i == 0 ? "motor 4" : "motor 2";
    if (!(d.base_us[i] > d.min_us && d.base_us[i] < d.max_us)) {
      throw InputError(fmt::format(
          "firmware design: the base signal of {} ({} µs) is not inside the saturation limits "
          "[{}, {}] µs: the output saturates at the base signal",
          motor, d.base_us[i], d.min_us, d.max_us));
    }
    if (d.k_int.isZero()) {
      for (const auto& s : d.schedule) {
        const double u = d.base_us[i] + (d.k_ref[i] - d.K(i, 0)) * s.value_rad;
        if (!(u > d.min_us && u < d.max_us)) {
          throw InputError(fmt::format(
              "firmware design: at the reference {:.4g}° the equilibrium output of {} is {:.6g} µs, "
              "outside (or at) the limits [{}, {}] µs: the gains saturate at the base signal",
              s.value_rad * kDegPerRad, motor, u, d.min_us, d.max_us));
        }
      }
    }
  }
  TimingPlan p;
  p.sample_ticks = static_cast<std::uint16_t>(std::round(ticks));
  const double pulse_window_ticks = 2.0 * d.max_us * TimingPlan::kTicksPerUs + 200.0;
  if (pulse_window_ticks >= p.sample_ticks) {
    throw InputError(fmt::format(
        "firmware design: sample_time_s = {} s is too short for the two sequential ESC pulses "
        "(2 × {} µs + 100 µs)",
        d.sample_time_s, d.max_us));
  }
  p.pulse_offset_ticks = static_cast<std::uint16_t>(p.sample_ticks - pulse_window_ticks);
  p.frame_ticks = static_cast<std::uint8_t>(std::ceil(0.020 / d.sample_time_s - 1e-9));
  if (p.frame_ticks < 1) p.frame_ticks = 1;
  p.arm_ticks = static_cast<std::uint16_t>(std::round(d.arm_time_s / d.sample_time_s));
  if (d.arm_time_s / d.sample_time_s > 65535.0) {
    throw InputError("firmware design: arm_time_s is too long for the sample time");
  }
  p.arm_pulse_ticks = static_cast<std::uint16_t>(std::round(d.arm_pulse_us * TimingPlan::kTicksPerUs));
  return p;
}

embedded::ControllerParams controller_params(const FirmwareDesign& d) {
  plan_timing(d);
  embedded::ControllerParams p{};
  p.sample_time_s = static_cast<float>(d.sample_time_s);
  p.filter_alpha = static_cast<float>(d.filter_alpha);
  for (int i = 0; i < 2; ++i) {
    p.base_us[i] = static_cast<float>(d.base_us[i]);
    p.k_angle_us_per_deg[i] = static_cast<float>(d.K(i, 0) * kRadPerDeg);
    p.k_rate_us_per_deg_s[i] = static_cast<float>(d.K(i, 1) * kRadPerDeg);
    p.k_ref_us_per_deg[i] = static_cast<float>(d.k_ref[i] * kRadPerDeg);
    p.k_int_us_per_deg_s[i] = static_cast<float>(d.k_int[i] * kRadPerDeg);
  }
  p.min_us = static_cast<float>(d.min_us);
  p.max_us = static_cast<float>(d.max_us);
  p.ticks_per_us = static_cast<float>(TimingPlan::kTicksPerUs);
  p.schedule.count = static_cast<std::uint8_t>(d.schedule.size());
  for (std::size_t i = 0; i < d.schedule.size(); ++i) {
    p.schedule.segments[i].end_s = static_cast<float>(d.schedule[i].end_s);
    p.schedule.segments[i].value_deg = static_cast<float>(d.schedule[i].value_rad * kDegPerRad);
  }
  return p;
}

FirmwareDesign design_from_config(const io::ConfigNode& n) {
  n.check_keys({"sample_time_s", "gain_matrix", "gain_unit", "reference_gain", "integral_gain",
                "base_signal_us", "saturation_us", "filter_alpha", "schedule", "arm_time_s",
                "arm_pulse_us", "serial_baud"});
  FirmwareDesign d;
  d.origin = n.source();
  d.sample_time_s = n.positive_quantity("sample_time_s", "s");
  const double per_unit = n.choice<double>("gain_unit", {{"us_per_rad", 1.0}, {"us_per_deg", kDegPerRad}});
  // µs/deg → µs/rad multiplies by 180/π; the rate column is per (unit/s), the same factor.
  d.K = n.matrix("gain_matrix", 2, 2) * per_unit;
  d.k_ref = n.vector("reference_gain", 2) * per_unit;
  if (n.has("integral_gain")) d.k_int = n.vector("integral_gain", 2) * per_unit;
  d.base_us = n.vector("base_signal_us", 2);
  const Vector sat = n.vector("saturation_us", 2);
  d.min_us = sat[0];
  d.max_us = sat[1];
  d.filter_alpha = n.number("filter_alpha", 0.98);
  if (auto s = n.find("schedule")) {
    d.schedule.clear();
    for (const auto& e : s->elements()) {
      e.check_keys({"until_s", "reference_deg"});
      d.schedule.push_back({e.quantity("until_s", "s"),
                            e.quantity("reference_deg", "rad")});
    }
  }
  d.arm_time_s = n.nonnegative_quantity("arm_time_s", "s", 5.0);
  d.arm_pulse_us = n.number("arm_pulse_us", 1000.0);
  d.serial_baud = static_cast<long>(n.integer("serial_baud", 9600, 2000000, 250000));
  try {
    plan_timing(d);
  } catch (const InputError& e) {
    throw with_context(e, n.where());
  }
  return d;
}

}  // namespace quadlab::firmware
