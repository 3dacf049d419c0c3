/// \file
/// Builders for the figure kinds the studies need, on top of report/figure.h: time responses,
/// pole–zero maps, step responses with their metric markers, 3-D trajectories with references, and
/// grouped bar comparisons. They only assemble Figure/Subplot values (render with render_figure);
/// every builder validates its input and throws InputError naming the offending argument.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "quadlab/core/types.h"
#include "quadlab/report/figure.h"

namespace quadlab::report {

/// A signal sampled at the common time vector of a time-response plot.
struct NamedSignal {
  NamedSignal() = default;
  /// A signal with its legend name, samples and look (the members of the same names).
  NamedSignal(std::string name_, std::vector<double> values_,
              SeriesStyle style_ = SeriesStyle::kLine, std::string color_ = {})
      : name(std::move(name_)), values(std::move(values_)), style(style_),
        color(std::move(color_)) {}

  std::string name;            ///< legend entry, e.g. "θ (LQR)"
  std::vector<double> values;  ///< same length as the time vector
  SeriesStyle style = SeriesStyle::kLine;  ///< how the signal is drawn (kStep for sampled signals)
  std::string color;           ///< "#rrggbb", empty = colour cycle
};

/// Converts an Eigen vector to the std::vector a Series holds.
std::vector<double> to_std(const Eigen::Ref<const Vector>& v);

/// One subplot with every signal of `signals` against time `t_s` [s]. Throws InputError if
/// `signals` is empty or a signal's length differs from t_s.
Subplot time_subplot(const std::vector<double>& t_s, const std::vector<NamedSignal>& signals,
                     std::string ylabel, std::string title = {}, std::string xlabel = "t [s]");

/// A one-subplot figure of several time responses sharing the axis `ylabel` (with its unit).
Figure time_response_figure(std::string title, const std::vector<double>& t_s,
                            const std::vector<NamedSignal>& signals, std::string ylabel);

/// Poles and zeros of one system (e.g. "open loop", "closed loop").
struct PoleZeroSet {
  std::string name;     ///< legend entry of the set
  ComplexVector poles;  ///< drawn as × (may be empty if zeros are given)
  ComplexVector zeros;  ///< drawn as ○
  std::string color;    ///< empty = colour cycle
};

/// s-plane (continuous) or z-plane (discrete, unit circle drawn) map.
enum class PlaneKind { kContinuous, kDiscrete };

/// A pole–zero map: poles ×, zeros ○, one colour per set, the axes through the origin (s-plane)
/// or the unit circle (z-plane), equal aspect ratio. The y range is symmetric and at least 30 %
/// of the x span so that real-axis poles do not give a flat map. Units: s-plane axes in [1/s],
/// z-plane axes dimensionless. Throws InputError if no set has a pole or zero, or a value is not
/// finite.
Subplot pole_zero_subplot(const std::vector<PoleZeroSet>& sets, PlaneKind plane,
                          std::string title = {});

/// A one-subplot figure of pole_zero_subplot.
Figure pole_zero_figure(std::string title, const std::vector<PoleZeroSet>& sets, PlaneKind plane);

/// The metrics of a step response, as computed by the caller (lti step-info). NaN or nullopt =
/// not available (e.g. no overshoot), and that marker is not drawn.
struct StepMarkers {
  double initial_value = 0.0;  ///< y0
  double final_value = 1.0;    ///< y_final (dashed line)
  double settling_band = 0.02;  ///< relative band of the settling time (0.02 = ±2 %)
  std::optional<double> rise_start_s;  ///< time of the lower rise crossing (10 %) [s]
  std::optional<double> rise_end_s;    ///< time of the upper rise crossing (90 %) [s]
  double rise_low = 0.1;               ///< fraction of the step at rise_start_s
  double rise_high = 0.9;              ///< fraction of the step at rise_end_s
  std::optional<double> settling_s;    ///< settling time [s] (vertical dotted line)
  std::optional<double> peak_s;        ///< peak time [s]
  std::optional<double> peak_value;    ///< y at the peak
};

/// A subplot of one step response y(t) with its markers: final value (dashed), settling band
/// (dotted), rise crossings, settling time and peak as points named with their values in the
/// legend ("rise 10–90 % 0.159 s", "settling (2 %) 0.246 s", "peak 1.010 at 0.345 s, Mp 1.00 %").
/// `unit` is the unit of y for the legend texts (e.g. "deg", may be empty). Throws InputError on
/// mismatched lengths or non-finite markers.
Subplot step_subplot(const std::vector<double>& t_s, const std::vector<double>& y,
                     const StepMarkers& markers, std::string name, std::string ylabel,
                     std::string unit = {}, std::string title = {});

/// A one-subplot figure of step_subplot.
Figure step_response_figure(std::string title, const std::vector<double>& t_s,
                            const std::vector<double>& y, const StepMarkers& markers,
                            std::string ylabel, std::string unit = {});

/// A path in 3-D [m].
struct Path3 {
  std::string name;  ///< legend entry
  ///@{
  /// Coordinates of the points [m], in the axes' frame (see trajectory_figure); same length.
  std::vector<double> x, y, z;
  ///@}
};

/// A 3-D line plot of the flown path (solid) and its reference (dashed), with a marker at the
/// start. Axis labels default to NED-free names "x [m]", "y [m]", "altitude [m]" — pass
/// altitude = −z_NED if the data are NED. Throws InputError on mismatched lengths.
Figure trajectory_figure(std::string title, const Path3& actual, const Path3& reference,
                         std::string xlabel = "x [m]", std::string ylabel = "y [m]",
                         std::string zlabel = "altitude [m]");

/// One group of bars (e.g. one controller) with one value per category.
struct BarGroup {
  std::string name;            ///< legend entry of the group
  std::vector<double> values;  ///< one value per category, in the categories' order
};

/// Grouped bar chart: one cluster per category (e.g. "rise time", "overshoot"), one bar per group
/// within it, category names as x tick labels. Throws InputError if sizes disagree.
Figure bar_comparison_figure(std::string title, const std::vector<std::string>& categories,
                             const std::vector<BarGroup>& groups, std::string ylabel);

}  // namespace quadlab::report
