#include "quadlab/firmware/sil.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "quadlab/core/error.h"

namespace quadlab::firmware {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

struct LawOutput {
  double r_deg, pwm_us[2], rate_deg_s, angle_deg;
  int pulse_ticks[2];
};

// The firmware's equations in double, written from the thesis's formulas (App. B), independent of
// the embedded code: std::atan2 and std::sqrt, time compared in whole steps.
class ReferenceLaw {
 public:
  explicit ReferenceLaw(const FirmwareDesign& d) : d_(d) {
    for (const auto& s : d.schedule) {
      end_steps_.push_back(std::llround(s.end_s / d.sample_time_s));
    }
  }
  LawOutput step(const embedded::mpu6050::RawSample& s) {
    LawOutput o{};
    o.rate_deg_s = s.gyro[1] / 131.0;
    const double ax = s.accel[0] / 16384.0, ay = s.accel[1] / 16384.0, az = s.accel[2] / 16384.0;
    const double acc = std::atan(-ax / std::sqrt(ay * ay + az * az)) * kDegPerRad;
    angle_ = d_.filter_alpha * (angle_ + o.rate_deg_s * d_.sample_time_s) +
             (1.0 - d_.filter_alpha) * acc;
    o.angle_deg = angle_;
    std::size_t seg = 0;
    while (seg + 1 < end_steps_.size() && k_ > end_steps_[seg]) ++seg;
    o.r_deg = d_.schedule[seg].value_rad * kDegPerRad;
    bool saturated = false;
    for (int i = 0; i < 2; ++i) {
      // gains per degree: µs/rad · rad/deg
      double u = d_.base_us[i] - d_.K(i, 0) / kDegPerRad * angle_ -
                 d_.K(i, 1) / kDegPerRad * o.rate_deg_s + d_.k_ref[i] / kDegPerRad * o.r_deg -
                 d_.k_int[i] / kDegPerRad * z_;
      if (u < d_.min_us || u > d_.max_us) saturated = true;
      u = std::clamp(u, d_.min_us, d_.max_us);
      o.pwm_us[i] = u;
      o.pulse_ticks[i] = static_cast<int>(std::lround(u * TimingPlan::kTicksPerUs));
    }
    if (!d_.k_int.isZero() && !saturated) z_ += d_.sample_time_s * (o.r_deg - angle_);
    ++k_;
    return o;
  }

 private:
  const FirmwareDesign& d_;
  std::vector<long long> end_steps_;
  double angle_ = 0.0, z_ = 0.0;
  long long k_ = 0;
};

class FloatLaw {
 public:
  explicit FloatLaw(const FirmwareDesign& d) : params_(controller_params(d)) {
    controller_.reset(&params_);
  }
  LawOutput step(const embedded::mpu6050::RawSample& s) {
    embedded::StepOutput out{};
    controller_.step(s, &out);
    LawOutput o{};
    o.r_deg = out.reference_deg;
    for (int i = 0; i < 2; ++i) o.pwm_us[i] = out.pwm_us(static_cast<std::uint8_t>(i), params_.ticks_per_us);
    o.rate_deg_s = out.rate_deg_s();
    o.angle_deg = out.angle_deg;
    for (int i = 0; i < 2; ++i) o.pulse_ticks[i] = out.pulse_ticks[i];
    return o;
  }

 private:
  embedded::ControllerParams params_;
  embedded::RigController controller_;
};

template <class Law>
LoopResponse run(const FirmwareDesign& d, const RigPlant& plant, const SilOptions& o, Law& law) {
  const TimingPlan plan = plan_timing(d);
  const double Ts = d.sample_time_s;
  const double tick_s = 1.0 / (TimingPlan::kTicksPerUs * 1e6);
  const auto steps = static_cast<long long>(std::floor(o.duration_s / Ts + 1e-9)) + 1;
  LoopResponse r;
  EscCommand u = d.base_us;
  RigState x = plant.rest_state(u);
  double t = 0.0;  // plant time
  // Moves the plant to time `to` with u held.
  const auto go = [&](double to) {
    advance(plant, x, u, to - t, o.max_step_s);
    t = to;
  };
  for (long long k = 0; k < steps; ++k) {
    const double tk = k * Ts;
    go(tk + o.sensor_delay_s);
    const LawOutput out = law.step(sensor_sample(x));
    r.time_s.push_back(tk);
    r.reference_deg.push_back(out.r_deg);
    r.pwm4_us.push_back(out.pwm_us[0]);
    r.pwm2_us.push_back(out.pwm_us[1]);
    r.rate_deg_s.push_back(out.rate_deg_s);
    r.angle_est_deg.push_back(out.angle_deg);
    r.angle_deg.push_back(x[0] * kDegPerRad);
    if ((plan.arm_ticks + k) % plan.frame_ticks == 0) {
      const double fall4 = tk + (plan.pulse_offset_ticks + out.pulse_ticks[0]) * tick_s;
      const double fall2 = fall4 + out.pulse_ticks[1] * tick_s;
      go(fall4);
      u[0] = out.pulse_ticks[0] / TimingPlan::kTicksPerUs;
      go(fall2);
      u[1] = out.pulse_ticks[1] / TimingPlan::kTicksPerUs;
    }
  }
  return r;
}

}  // namespace

LoopResponse simulate_sil(const FirmwareDesign& design, const RigPlant& plant,
                          const SilOptions& options) {
  plan_timing(design);
  if (!(options.duration_s >= 0.0) || !(options.max_step_s > 0.0) ||
      !(options.sensor_delay_s >= 0.0 && options.sensor_delay_s < design.sample_time_s)) {
    throw InputError("sil: duration must be ≥ 0, the RK4 step > 0 and the sensor delay in [0, Ts)");
  }
  if (options.precision == LawPrecision::kDoubleReference) {
    ReferenceLaw law(design);
    return run(design, plant, options, law);
  }
  FloatLaw law(design);
  return run(design, plant, options, law);
}

double rms_difference(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / static_cast<double>(n));
}

StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y, double t_step,
                         double t_end, double y0, double y_final) {
  StepMetrics m;
  m.final_value = y_final;
  const double span = y_final - y0;
  if (span == 0.0) throw InputError("step_metrics: the step has zero height");
  std::vector<double> tt, yy;
  for (std::size_t i = 0; i < std::min(t.size(), y.size()); ++i) {
    if (t[i] >= t_step && t[i] < t_end) {
      tt.push_back(t[i] - t_step);
      yy.push_back((y[i] - y0) / span);  // normalised: 0 → 1
    }
  }
  if (tt.size() < 2) throw InputError("step_metrics: fewer than two samples in the step window");
  const auto cross = [&](double level) {  // first time the normalised response reaches level
    for (std::size_t i = 1; i < tt.size(); ++i) {
      if (yy[i] >= level && yy[i - 1] < level) {
        return tt[i - 1] + (level - yy[i - 1]) / (yy[i] - yy[i - 1]) * (tt[i] - tt[i - 1]);
      }
    }
    return std::numeric_limits<double>::quiet_NaN();
  };
  m.rise_time_s = cross(0.9) - cross(0.1);
  const auto peak = std::max_element(yy.begin(), yy.end());
  m.peak = y0 + *peak * span;
  m.peak_time_s = tt[static_cast<std::size_t>(peak - yy.begin())];
  m.overshoot_percent = std::max(0.0, (*peak - 1.0) * 100.0);
  m.settling_time_s = 0.0;
  for (std::size_t i = tt.size() - 1; i > 0; --i) {
    if (std::abs(yy[i - 1] - 1.0) > 0.02) {  // last exit from the band, between i−1 and i
      const double e0 = std::abs(yy[i - 1] - 1.0), e1 = std::abs(yy[i] - 1.0);
      m.settling_time_s = e1 > 0.02 ? tt[i] : tt[i - 1] + (e0 - 0.02) / (e0 - e1) * (tt[i] - tt[i - 1]);
      break;
    }
  }
  return m;
}

std::string format_log(const LoopResponse& r) {
  std::string s;
  for (std::size_t i = 0; i < r.size(); ++i) {
    s += fmt::format("{:.3f}\t{:.2f}\t{:.2f}\t{:.2f}\t{:.2f}\t{:.2f}\r\n", r.time_s[i],
                     r.reference_deg[i], r.pwm4_us[i], r.pwm2_us[i], r.rate_deg_s[i],
                     r.angle_est_deg[i]);
  }
  return s;
}

}  // namespace quadlab::firmware
