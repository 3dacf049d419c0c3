/// \file
/// Declarative figures rendered by gnuplot to SVG and PNG, with the plotted data written beside
/// each figure as CSV (see docs/report.md).
///
/// A Figure is plain data: a title and a grid of subplots, each with labelled axes (units in the
/// label text, e.g. "t [s]") and one or more series. `render_figure` validates it, writes a gnuplot
/// script and a data file into a private temporary directory, runs gnuplot with a timeout (no
/// pipes, stdin from /dev/null), and moves the results into place with io::write_file_atomic:
///
/// ~~~
///     <stem>.svg   fixed-size SVG, enhanced text, white background
///     <stem>.png   the same figure through gnuplot's pngcairo terminal
///     <stem>.csv   every plotted point: subplot,series,x,y[,z]
/// ~~~
///
/// Look: MATLAB-like defaults — a title, grid, labelled axes, a legend that does not cover data
/// (below the axes unless asked otherwise), x range tight to the data, y range padded by 5 % (a
/// constant series gets a symmetric pad instead of a flat autoscaled line), a fixed colour cycle.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "quadlab/core/types.h"

namespace quadlab::report {

/// How a series is drawn.
enum class SeriesStyle {
  kLine,     ///< solid line through the points
  kDashed,   ///< dashed line (references, bounds)
  kDotted,   ///< dotted line (secondary references)
  kPoints,   ///< markers only (measurements, poles, zeros)
  kLinePoints,  ///< line with markers
  kStep,     ///< staircase: y[k] held from x[k] to x[k+1] (zero-order hold, discrete signals)
  kBars,     ///< vertical bars of width `bar_width` centred at x (comparisons)
};

/// Marker shape for kPoints / kLinePoints. kAuto takes the next shape of a fixed cycle (circle,
/// square, triangle, diamond, cross, plus, dot) by the series' position in its subplot.
enum class Marker { kAuto, kCross, kCircle, kSquare, kTriangle, kDiamond, kPlus, kDot };

/// Where a subplot's legend goes.
enum class LegendPosition {
  kAuto,          ///< below the axes (never covers data); none if no series has a name
  kBelow,         ///< below the axes, horizontal, several columns
  kOutsideRight,  ///< right of the axes, one column
  kInsideTopRight,     ///< inside the axes, top right corner (may cover data)
  kInsideTopLeft,      ///< inside the axes, top left corner (may cover data)
  kInsideBottomRight,  ///< inside the axes, bottom right corner (may cover data)
  kInsideBottomLeft,   ///< inside the axes, bottom left corner (may cover data)
  kNone,               ///< no legend
};

/// How strings (titles, labels, series names) are interpreted.
enum class TextMarkup {
  kPlain,     ///< literal text; gnuplot's special characters (_ ^ { } @ & ~ \ ") are escaped
  kEnhanced,  ///< gnuplot enhanced text: "ω_n", "x^2", "K_{11}" (only `"` and `\` are escaped)
};

/// One plotted data set. x, y (and z in 3-D subplots) have the same length ≥ 1 and are finite.
struct Series {
  Series() = default;
  /// A 2-D series (set z afterwards for a 3-D one).
  Series(std::string name_, std::vector<double> x_, std::vector<double> y_,
         SeriesStyle style_ = SeriesStyle::kLine, std::string color_ = {})
      : name(std::move(name_)), x(std::move(x_)), y(std::move(y_)), style(style_),
        color(std::move(color_)) {}

  std::string name;  ///< legend entry; empty = not in the legend
  std::vector<double> x;  ///< abscissae, in the units of the subplot's xlabel
  std::vector<double> y;  ///< ordinates, same length as x
  std::vector<double> z;  ///< only for 3-D subplots (Subplot::three_d); must be empty otherwise
  SeriesStyle style = SeriesStyle::kLine;  ///< how the series is drawn
  Marker marker = Marker::kAuto;           ///< marker shape (kPoints and kLinePoints only)
  std::string color;         ///< "#rrggbb"; empty = next colour of the cycle
  double line_width = 1.5;   ///< in gnuplot line-width units (1 ≈ 1 px at 96 dpi)
  double marker_size = 1.0;  ///< gnuplot point-size multiplier
  double bar_width = 0.8;    ///< width of kBars boxes, in x units
};

/// A closed interval of an axis, min < max.
struct Range {
  double min = 0.0;  ///< lower end, in axis units
  double max = 1.0;  ///< upper end, in axis units (> min)
};

/// A horizontal or vertical reference line across the whole subplot (e.g. the ±2 % settling band
/// or a settling-time marker). Not part of the CSV (it is annotation, not data).
struct ReferenceLine {
  /// Which coordinate is fixed: kX draws a vertical line at x = value, kY a horizontal one at
  /// y = value.
  enum class Axis { kX, kY };
  Axis axis = Axis::kY;            ///< kX: vertical line, kY: horizontal line
  double value = 0.0;              ///< where the line is, in that axis' units
  std::string color = "#7f7f7f";   ///< "#rrggbb"
  SeriesStyle style = SeriesStyle::kDashed;  ///< kLine, kDashed or kDotted
};

/// A text label placed at data coordinates (x, y), with an optional small dot at the point.
struct Annotation {
  double x = 0.0;     ///< x of the point, in x-axis units
  double y = 0.0;     ///< y of the point, in y-axis units
  std::string text;   ///< the label (interpreted per Figure::markup)
  bool dot = false;   ///< also draw a small dark dot at (x, y)
  ///@{
  /// Offset of the text from the point, in character widths (dx) and heights (dy).
  double dx_chars = 0.5;
  double dy_chars = 0.5;
  ///@}
};

/// A custom x tick: label `text` at x = `value` (bar charts).
struct Tick {
  double value = 0.0;  ///< position on the x axis, in x units
  std::string text;    ///< the label shown there
};

/// One set of axes.
struct Subplot {
  std::string title;   ///< optional subplot title
  std::string xlabel;  ///< with unit, e.g. "t [s]"
  std::string ylabel;  ///< with unit, e.g. "θ [deg]"
  std::string zlabel;  ///< 3-D only
  std::vector<Series> series;  ///< at least one
  ///@{
  /// Axis limits; unset = from the data (see the file comment). zrange only in 3-D.
  std::optional<Range> xrange, yrange, zrange;
  ///@}
  bool log_x = false;  ///< logarithmic x axis (data must be > 0)
  bool log_y = false;  ///< logarithmic y axis (data must be > 0)
  bool equal_aspect = false;  ///< one unit of x has the length of one unit of y (pole maps);
                              ///< in 3-D: equal x, y and z scales
  bool three_d = false;       ///< 3-D line plot (every series has z)
  double view_rot_x_deg = 60.0;  ///< 3-D view: rotation about the screen x axis [deg]
  double view_rot_z_deg = 30.0;  ///< 3-D view: rotation about the z axis [deg]
  LegendPosition legend = LegendPosition::kAuto;  ///< where the legend goes
  std::vector<ReferenceLine> reference_lines;     ///< lines across the axes (bands, markers)
  std::vector<Annotation> annotations;            ///< text labels at data points
  std::vector<Tick> xticks;  ///< custom x ticks (replace the numeric ones); empty = automatic
};

/// A figure: a title over a grid of subplots filled row by row.
struct Figure {
  std::string title;              ///< shown above the grid; also names the figure in messages
  std::vector<Subplot> subplots;  ///< at least one
  int columns = 1;                ///< subplot grid columns (rows = ceil(n / columns))
  int width_px = 900;             ///< SVG/PNG width [px]
  int height_px = 0;              ///< SVG/PNG height [px]; 0 = 80 + 320 per subplot row
  TextMarkup markup = TextMarkup::kPlain;  ///< how every string of the figure is interpreted
};

/// How render_figure runs gnuplot and what it writes.
struct RenderOptions {
  /// gnuplot executable: a path, or a name looked up on PATH. Empty = $QUADLAB_GNUPLOT if set,
  /// else "gnuplot".
  std::string gnuplot;
  double timeout_s = 60.0;  ///< gnuplot is killed after this many seconds of wall time
  bool svg = true;  ///< write `<stem>.svg`
  bool png = true;  ///< write `<stem>.png`
  bool csv = true;  ///< write `<stem>.csv` (the plotted data)
  double png_scale = 1.0;  ///< PNG size = SVG size × png_scale (e.g. 2 for print)
  /// Largest number of points of one series handed to gnuplot (0 = all). Longer series are
  /// thinned without visible change (see gnuplot_data); the CSV always has every point.
  std::size_t max_points_per_series = 4000;
};

/// The files render_figure wrote (empty path = not requested).
struct RenderedFigure {
  std::filesystem::path svg;  ///< `<stem>.svg`, or empty
  std::filesystem::path png;  ///< `<stem>.png`, or empty
  std::filesystem::path csv;  ///< `<stem>.csv`, or empty
  std::string title;  ///< the figure's title
};

/// Checks that `fig` can be plotted: ≥ 1 subplot, ≥ 1 series per subplot, ≥ 1 point per series,
/// x/y(/z) of equal length, z only in 3-D subplots, all values finite, positive data on log axes,
/// ranges with min < max, colours "#rrggbb", positive sizes, columns ≥ 1.
/// Throws InputError naming the figure, subplot (1-based) and series.
void validate_figure(const Figure& fig);

/// The CSV of the plotted data: header "subplot,series,x,y" (",z" appended when any subplot is
/// 3-D), then one row per point; subplot is 1-based, series is the series name (or "series N"
/// when unnamed), RFC 4180 quoting, values with 17 significant digits (round-trip exact).
/// Throws InputError as validate_figure.
std::string figure_csv(const Figure& fig);

/// The gnuplot commands that draw `fig` once the terminal and output are set, reading the data
/// from `data_file` (blocks written by gnuplot_data). Exposed for tests and for users who want to
/// edit a figure in gnuplot. Throws InputError as validate_figure.
std::string gnuplot_commands(const Figure& fig, const std::string& data_file);

/// The gnuplot data file of `fig`: one block per series (in subplot order) separated by two
/// blank lines, so that block k is `index k`. With `max_points` > 0, a longer series is thinned
/// to at most that many points: a kStep series first loses the points that repeat both
/// neighbours' value (lossless); a 2-D series with non-decreasing x keeps, per bucket of
/// consecutive points, the first, last, minimum and maximum (max_points / 4 buckets — more than
/// the axes have pixels, so the drawn envelope, peaks included, is unchanged); other series keep
/// every k-th point and the last.
std::string gnuplot_data(const Figure& fig, std::size_t max_points = 0);

/// Renders `fig` to `<stem>.svg`, `<stem>.png` and `<stem>.csv` (as selected in `opt`); creates
/// missing directories. `stem` is a path without extension, e.g. out/1dof/fig15_step.
/// Throws InputError for an invalid figure or an unwritable destination, NumericalError if gnuplot
/// cannot be started (not installed), exits with an error (its stderr is quoted), times out, or
/// writes an empty or malformed file.
RenderedFigure render_figure(const Figure& fig, const std::filesystem::path& stem,
                             const RenderOptions& opt = {});

/// The version line of the gnuplot that render_figure would use ("gnuplot 5.4 patchlevel 4"), or
/// an empty string if it cannot be run.
std::string gnuplot_version(const RenderOptions& opt = {});

/// The default colour cycle (MATLAB's "lines" order): "#0072BD", "#D95319", ...
const std::vector<std::string>& color_cycle();

}  // namespace quadlab::report
