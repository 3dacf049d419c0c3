#include "quadlab/report/plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "quadlab/core/error.h"

namespace quadlab::report {
namespace {

void require_finite_opt(const std::optional<double>& v, const char* what) {
  if (v && !std::isfinite(*v)) throw InputError(fmt::format("step markers: {} is not finite", what));
}

std::string with_unit(double v, const std::string& unit) {
  return unit.empty() ? fmt::format("{:.4g}", v) : fmt::format("{:.4g} {}", v, unit);
}

}  // namespace

std::vector<double> to_std(const Eigen::Ref<const Vector>& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Subplot time_subplot(const std::vector<double>& t_s, const std::vector<NamedSignal>& signals,
                     std::string ylabel, std::string title, std::string xlabel) {
  if (signals.empty()) throw InputError("time_subplot: no signals to plot");
  Subplot sp;
  sp.title = std::move(title);
  sp.xlabel = std::move(xlabel);
  sp.ylabel = std::move(ylabel);
  for (const auto& s : signals) {
    if (s.values.size() != t_s.size()) {
      throw InputError(fmt::format("time_subplot: signal \"{}\" has {} samples but t has {}",
                                   s.name, s.values.size(), t_s.size()));
    }
    Series ser;
    ser.name = s.name;
    ser.x = t_s;
    ser.y = s.values;
    ser.style = s.style;
    ser.color = s.color;
    sp.series.push_back(std::move(ser));
  }
  return sp;
}

Figure time_response_figure(std::string title, const std::vector<double>& t_s,
                            const std::vector<NamedSignal>& signals, std::string ylabel) {
  Figure f;
  f.title = std::move(title);
  f.subplots.push_back(time_subplot(t_s, signals, std::move(ylabel)));
  f.height_px = 480;
  return f;
}

Subplot pole_zero_subplot(const std::vector<PoleZeroSet>& sets, PlaneKind plane, std::string title) {
  Subplot sp;
  sp.title = std::move(title);
  const bool discrete = plane == PlaneKind::kDiscrete;
  sp.xlabel = discrete ? "Re(z)" : "real axis σ [1/s]";
  sp.ylabel = discrete ? "Im(z)" : "imaginary axis ω [rad/s]";
  sp.equal_aspect = true;
  double xmin = discrete ? -1.0 : 0.0, xmax = discrete ? 1.0 : 0.0;
  double ymax = discrete ? 1.0 : 0.0;
  std::size_t count = 0;
  std::size_t color_index = 0;
  for (const auto& set : sets) {
    const std::string color =
        set.color.empty() ? color_cycle()[color_index++ % color_cycle().size()] : set.color;
    auto add = [&](const ComplexVector& v, Marker m, const std::string& what) {
      if (v.size() == 0) return;
      Series s;
      s.name = set.name.empty() ? what : set.name + " " + what;
      s.style = SeriesStyle::kPoints;
      s.marker = m;
      s.marker_size = 1.8;
      s.line_width = 2.0;
      s.color = color;
      for (Eigen::Index k = 0; k < v.size(); ++k) {
        if (!std::isfinite(v[k].real()) || !std::isfinite(v[k].imag())) {
          throw InputError(fmt::format("pole_zero_subplot: {} {} #{} is not finite", set.name, what, k + 1));
        }
        s.x.push_back(v[k].real());
        s.y.push_back(v[k].imag());
        xmin = std::min(xmin, v[k].real());
        xmax = std::max(xmax, v[k].real());
        ymax = std::max(ymax, std::abs(v[k].imag()));
      }
      count += static_cast<std::size_t>(v.size());
      sp.series.push_back(std::move(s));
    };
    add(set.poles, Marker::kCross, "poles");
    add(set.zeros, Marker::kCircle, "zeros");
  }
  if (count == 0) throw InputError("pole_zero_subplot: no poles or zeros to plot");
  if (discrete) {
    Series circle;
    circle.name = "unit circle";
    circle.style = SeriesStyle::kDotted;
    circle.color = "#7f7f7f";
    circle.line_width = 1.0;
    for (int k = 0; k <= 360; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 360.0;
      circle.x.push_back(std::cos(a));
      circle.y.push_back(std::sin(a));
    }
    sp.series.insert(sp.series.begin(), std::move(circle));
  } else {
    sp.reference_lines.push_back({ReferenceLine::Axis::kX, 0.0, "#7f7f7f", SeriesStyle::kDotted});
  }
  sp.reference_lines.push_back({ReferenceLine::Axis::kY, 0.0, "#7f7f7f", SeriesStyle::kDotted});
  // Ranges: pad 10 %; symmetric y at least 30 % of the x span (a real-axis-only map is not flat).
  double span = xmax - xmin;
  if (span <= 0.0) span = std::max(1.0, 2.0 * std::abs(xmax));
  const double pad = 0.1 * std::max(span, 2.0 * ymax);
  const double yhalf = std::max(ymax + pad, 0.3 * span);
  sp.xrange = Range{xmin - pad, xmax + pad};
  sp.yrange = Range{-yhalf, yhalf};
  return sp;
}

Figure pole_zero_figure(std::string title, const std::vector<PoleZeroSet>& sets, PlaneKind plane) {
  Figure f;
  f.title = std::move(title);
  f.subplots.push_back(pole_zero_subplot(sets, plane));
  // Equal aspect: size the figure to the map so that it has no large empty bands.
  const Range& x = *f.subplots[0].xrange;
  const Range& y = *f.subplots[0].yrange;
  const double axes_px = 560.0 * (y.max - y.min) / (x.max - x.min);
  f.width_px = 760;
  f.height_px = static_cast<int>(std::clamp(axes_px + 170.0, 380.0, 760.0));
  return f;
}

Subplot step_subplot(const std::vector<double>& t_s, const std::vector<double>& y,
                     const StepMarkers& m, std::string name, std::string ylabel, std::string unit,
                     std::string title) {
  if (t_s.size() != y.size()) {
    throw InputError(fmt::format("step_subplot: y has {} samples but t has {}", y.size(), t_s.size()));
  }
  if (!std::isfinite(m.initial_value) || !std::isfinite(m.final_value) ||
      !std::isfinite(m.settling_band) || m.settling_band < 0.0 || !std::isfinite(m.rise_low) ||
      !std::isfinite(m.rise_high)) {
    throw InputError("step_subplot: initial/final value, band and rise fractions must be finite");
  }
  require_finite_opt(m.rise_start_s, "rise_start_s");
  require_finite_opt(m.rise_end_s, "rise_end_s");
  require_finite_opt(m.settling_s, "settling_s");
  require_finite_opt(m.peak_s, "peak_s");
  require_finite_opt(m.peak_value, "peak_value");
  if (m.peak_s.has_value() != m.peak_value.has_value()) {
    throw InputError("step_subplot: peak_s and peak_value go together");
  }

  Subplot sp;
  sp.title = std::move(title);
  sp.xlabel = "t [s]";
  sp.ylabel = std::move(ylabel);
  Series resp;
  resp.name = std::move(name);
  resp.x = t_s;
  resp.y = y;
  resp.line_width = 2.0;
  resp.color = color_cycle()[0];
  sp.series.push_back(std::move(resp));

  const double step = m.final_value - m.initial_value;
  Series final_line;
  final_line.name = "final value " + with_unit(m.final_value, unit);
  final_line.style = SeriesStyle::kDashed;
  final_line.color = "#404040";
  final_line.line_width = 1.0;
  if (!t_s.empty()) {
    final_line.x = {t_s.front(), t_s.back()};
    final_line.y = {m.final_value, m.final_value};
    sp.series.push_back(final_line);
  }
  if (m.settling_band > 0.0 && step != 0.0) {
    const double b = std::abs(step) * m.settling_band;
    sp.reference_lines.push_back({ReferenceLine::Axis::kY, m.final_value + b, "#9a9a9a", SeriesStyle::kDotted});
    sp.reference_lines.push_back({ReferenceLine::Axis::kY, m.final_value - b, "#9a9a9a", SeriesStyle::kDotted});
  }
  if (m.rise_start_s || m.rise_end_s) {
    Series rise;
    rise.style = SeriesStyle::kPoints;
    rise.marker = Marker::kSquare;
    rise.marker_size = 1.3;
    rise.color = color_cycle()[1];
    if (m.rise_start_s) {
      rise.x.push_back(*m.rise_start_s);
      rise.y.push_back(m.initial_value + m.rise_low * step);
    }
    if (m.rise_end_s) {
      rise.x.push_back(*m.rise_end_s);
      rise.y.push_back(m.initial_value + m.rise_high * step);
    }
    const std::string span = fmt::format("{:.0f}–{:.0f} %", 100.0 * m.rise_low, 100.0 * m.rise_high);
    rise.name = (m.rise_start_s && m.rise_end_s)
                    ? fmt::format("rise {} {:.4g} s", span, *m.rise_end_s - *m.rise_start_s)
                    : "rise " + span + " crossing";
    sp.series.push_back(std::move(rise));
  }
  if (m.settling_s) {
    Series settle;
    settle.style = SeriesStyle::kPoints;
    settle.marker = Marker::kTriangle;
    settle.marker_size = 1.4;
    settle.color = color_cycle()[4];
    settle.name = fmt::format("settling ({:.3g} %) {:.4g} s", 100.0 * m.settling_band, *m.settling_s);
    // The point on the response at the settling time (linear interpolation of y).
    double ys = m.final_value;
    for (std::size_t k = 1; k < t_s.size(); ++k) {
      if (t_s[k] >= *m.settling_s && t_s[k - 1] <= *m.settling_s) {
        const double dt = t_s[k] - t_s[k - 1];
        const double a = dt > 0.0 ? (*m.settling_s - t_s[k - 1]) / dt : 0.0;
        ys = y[k - 1] + a * (y[k] - y[k - 1]);
        break;
      }
    }
    settle.x = {*m.settling_s};
    settle.y = {ys};
    sp.series.push_back(std::move(settle));
    sp.reference_lines.push_back({ReferenceLine::Axis::kX, *m.settling_s, color_cycle()[4], SeriesStyle::kDotted});
  }
  if (m.peak_s) {
    Series peak;
    peak.style = SeriesStyle::kPoints;
    peak.marker = Marker::kDiamond;
    peak.marker_size = 1.5;
    peak.color = color_cycle()[6];
    // lti::step_info's Overshoot: 100·max(0, s·(peak − yf))/|Δ|, s = sign(Δ) — a response that
    // stays below its final value has 0 % overshoot, not a negative one.
    const double mp = step != 0.0 ? 100.0 * std::max(0.0, (step > 0 ? 1.0 : -1.0) * (*m.peak_value - m.final_value)) /
                                        std::abs(step)
                                  : 0.0;
    peak.name = fmt::format("peak {} at {:.4g} s, overshoot {:.3g} %", with_unit(*m.peak_value, unit),
                            *m.peak_s, mp);
    peak.x = {*m.peak_s};
    peak.y = {*m.peak_value};
    sp.series.push_back(std::move(peak));
  }
  return sp;
}

Figure step_response_figure(std::string title, const std::vector<double>& t_s,
                            const std::vector<double>& y, const StepMarkers& markers,
                            std::string ylabel, std::string unit) {
  Figure f;
  f.title = std::move(title);
  f.subplots.push_back(step_subplot(t_s, y, markers, "response", std::move(ylabel), std::move(unit)));
  f.height_px = 500;
  return f;
}

Figure trajectory_figure(std::string title, const Path3& actual, const Path3& reference,
                         std::string xlabel, std::string ylabel, std::string zlabel) {
  auto series = [](const Path3& p, const char* what) {
    if (p.x.size() != p.y.size() || p.x.size() != p.z.size()) {
      throw InputError(fmt::format("trajectory_figure: {} path \"{}\" has x, y, z of sizes {}, {}, {}",
                                   what, p.name, p.x.size(), p.y.size(), p.z.size()));
    }
    Series s;
    s.name = p.name;
    s.x = p.x;
    s.y = p.y;
    s.z = p.z;
    return s;
  };
  Subplot sp;
  sp.three_d = true;
  sp.xlabel = std::move(xlabel);
  sp.ylabel = std::move(ylabel);
  sp.zlabel = std::move(zlabel);
  Series ref = series(reference, "reference");
  ref.style = SeriesStyle::kDashed;
  ref.color = "#000000";
  ref.line_width = 1.2;
  Series act = series(actual, "actual");
  act.color = color_cycle()[0];
  act.line_width = 2.0;
  // The flown path first, the reference dashed on top of it: where they coincide both stay visible.
  if (!act.x.empty()) {
    Series start;
    start.name = "start";
    start.style = SeriesStyle::kPoints;
    start.marker = Marker::kDot;
    start.marker_size = 1.2;
    start.color = color_cycle()[1];
    start.x = {act.x.front()};
    start.y = {act.y.front()};
    start.z = {act.z.front()};
    sp.series.push_back(std::move(act));
    sp.series.push_back(std::move(ref));
    sp.series.push_back(std::move(start));
  } else {
    sp.series.push_back(std::move(act));  // validate_figure reports the empty path
    sp.series.push_back(std::move(ref));
  }
  Figure f;
  f.title = std::move(title);
  f.subplots.push_back(std::move(sp));
  f.width_px = 860;
  f.height_px = 680;
  return f;
}

Figure bar_comparison_figure(std::string title, const std::vector<std::string>& categories,
                             const std::vector<BarGroup>& groups, std::string ylabel) {
  if (categories.empty() || groups.empty()) {
    throw InputError("bar_comparison_figure: needs at least one category and one group");
  }
  Subplot sp;
  sp.ylabel = std::move(ylabel);
  sp.xlabel = "";
  const double n = static_cast<double>(groups.size());
  const double width = 0.8 / n;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].values.size() != categories.size()) {
      throw InputError(fmt::format("bar_comparison_figure: group \"{}\" has {} values for {} categories",
                                   groups[g].name, groups[g].values.size(), categories.size()));
    }
    Series s;
    s.name = groups[g].name;
    s.style = SeriesStyle::kBars;
    s.bar_width = width;
    for (std::size_t c = 0; c < categories.size(); ++c) {
      s.x.push_back(static_cast<double>(c) - 0.4 + width * (static_cast<double>(g) + 0.5));
      s.y.push_back(groups[g].values[c]);
    }
    sp.series.push_back(std::move(s));
  }
  for (std::size_t c = 0; c < categories.size(); ++c) sp.xticks.push_back({static_cast<double>(c), categories[c]});
  Figure f;
  f.title = std::move(title);
  f.subplots.push_back(std::move(sp));
  f.height_px = 460;
  return f;
}

}  // namespace quadlab::report
