#include "quadlab/report/figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "process.h"
#include "quadlab/core/error.h"
#include "quadlab/io/output.h"

namespace quadlab::report {
namespace {

std::string series_label(const Series& s, std::size_t index) {
  return s.name.empty() ? fmt::format("series {}", index + 1) : s.name;
}

std::string where(const Figure& fig, std::size_t sp, const Series* s = nullptr,
                  std::size_t si = 0) {
  std::string w = fmt::format("figure \"{}\", subplot {}", fig.title, sp + 1);
  if (s != nullptr) w += fmt::format(", series \"{}\"", series_label(*s, si));
  return w;
}

bool is_color(const std::string& c) {
  if (c.size() != 7 || c[0] != '#') return false;
  return std::all_of(c.begin() + 1, c.end(), [](char ch) { return std::isxdigit(static_cast<unsigned char>(ch)) != 0; });
}

void check_range(const std::optional<Range>& r, const char* axis, const std::string& w, bool log) {
  if (!r) return;
  if (!std::isfinite(r->min) || !std::isfinite(r->max) || !(r->min < r->max)) {
    throw InputError(fmt::format("{}: {} range [{}, {}] must be finite with min < max", w, axis,
                                 r->min, r->max));
  }
  if (log && r->min <= 0.0) {
    throw InputError(fmt::format("{}: {} range must be positive on a logarithmic axis", w, axis));
  }
}

void check_values(const std::vector<double>& v, const char* axis, const std::string& w, bool log) {
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) {
      throw InputError(fmt::format("{}: {}[{}] is {} (every plotted value must be finite)", w, axis,
                                   k, v[k]));
    }
    if (log && v[k] <= 0.0) {
      throw InputError(fmt::format("{}: {}[{}] = {} cannot be shown on a logarithmic axis", w,
                                   axis, k, v[k]));
    }
  }
}

// ---- text ----------------------------------------------------------------------------------

// A gnuplot double-quoted string literal for `text` (see TextMarkup).
std::string quote(const std::string& text, TextMarkup markup) {
  std::string q = "\"";
  for (char c : text) {
    switch (c) {
      case '\\': q += markup == TextMarkup::kPlain ? "\\\\\\\\" : "\\\\"; break;
      case '"': q += "\\\""; break;
      case '\n': q += "\\n"; break;
      case '\r': break;
      case '_': case '^': case '@': case '&': case '~': case '{': case '}':
        if (markup == TextMarkup::kPlain) q += "\\\\";
        q += c;
        break;
      default: q += c;
    }
  }
  q += '"';
  return q;
}

std::string num(double v) { return fmt::format("{:.17g}", v); }

// ---- ranges --------------------------------------------------------------------------------

struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

// Pads [lo, hi] by `frac` of its span on each side (multiplicatively on a log axis). A zero-span
// interval (constant data) gets ±10 % of its value, or ±1 around zero, so it is not drawn on the
// frame of a degenerate axis.
Range padded(Extent e, double frac, bool log) {
  if (e.empty()) return Range{0.0, 1.0};
  if (log) {
    double llo = std::log10(e.lo), lhi = std::log10(e.hi);
    if (lhi - llo < 1e-12) return Range{e.lo / 2.0, e.hi * 2.0};
    const double p = (lhi - llo) * frac;
    return Range{std::pow(10.0, llo - p), std::pow(10.0, lhi + p)};
  }
  const double span = e.hi - e.lo;
  const double scale = std::max(std::abs(e.lo), std::abs(e.hi));
  if (span <= 1e-12 * std::max(scale, 1e-300)) {
    const double pad = scale > 0.0 ? 0.1 * scale : 1.0;
    return Range{e.lo - pad, e.hi + pad};
  }
  return Range{e.lo - frac * span, e.hi + frac * span};
}

struct AxisRanges {
  Range x, y, z;
};

AxisRanges data_ranges(const Subplot& sp) {
  Extent ex, ey, ez;
  bool bars = false, all_points = true;
  double half_bar = 0.0;
  for (const auto& s : sp.series) {
    for (double v : s.x) ex.add(v);
    for (double v : s.y) ey.add(v);
    for (double v : s.z) ez.add(v);
    if (s.style == SeriesStyle::kBars) {
      bars = true;
      half_bar = std::max(half_bar, 0.5 * s.bar_width);
      ey.add(0.0);
    }
    if (s.style != SeriesStyle::kPoints) all_points = false;
  }
  for (const auto& r : sp.reference_lines) (r.axis == ReferenceLine::Axis::kX ? ex : ey).add(r.value);
  for (const auto& a : sp.annotations) {
    ex.add(a.x);
    ey.add(a.y);
  }
  AxisRanges r;
  if (sp.three_d) {
    r.x = padded(ex, 0.05, false);
    r.y = padded(ey, 0.05, false);
    r.z = padded(ez, 0.05, false);
  } else if (sp.equal_aspect) {
    r.x = padded(ex, 0.1, false);
    r.y = padded(ey, 0.1, false);
  } else {
    if (bars) {
      r.x = Range{ex.lo - half_bar - 0.3 * half_bar, ex.hi + half_bar + 0.3 * half_bar};
    } else {
      // Lines: x tight to the data (time axes start and end with the data). Markers only: pad.
      r.x = padded(ex, all_points ? 0.05 : 0.0, sp.log_x);
    }
    r.y = padded(ey, 0.05, sp.log_y);
    if (bars && ey.lo >= 0.0) r.y.min = 0.0;
  }
  if (sp.xrange) r.x = *sp.xrange;
  if (sp.yrange) r.y = *sp.yrange;
  if (sp.zrange) r.z = *sp.zrange;
  return r;
}

// ---- drawing -------------------------------------------------------------------------------

int marker_code(Marker m, std::size_t index) {
  switch (m) {
    case Marker::kCross: return 2;
    case Marker::kCircle: return 6;
    case Marker::kSquare: return 4;
    case Marker::kTriangle: return 8;
    case Marker::kDiamond: return 12;
    case Marker::kPlus: return 1;
    case Marker::kDot: return 7;
    case Marker::kAuto: break;
  }
  static const int cycle[] = {6, 4, 8, 12, 2, 1, 7};
  return cycle[index % std::size(cycle)];
}

int dash_code(SeriesStyle s) {
  switch (s) {
    case SeriesStyle::kDashed: return 2;
    case SeriesStyle::kDotted: return 3;
    default: return 1;
  }
}

std::size_t utf8_length(const std::string& s) {
  return static_cast<std::size_t>(std::count_if(s.begin(), s.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

LegendPosition effective_legend(const Subplot& sp) {
  const bool any_named = std::any_of(sp.series.begin(), sp.series.end(),
                                     [](const Series& s) { return !s.name.empty(); });
  if (!any_named) return LegendPosition::kNone;
  return sp.legend == LegendPosition::kAuto ? LegendPosition::kBelow : sp.legend;
}

// The legend, and for a legend below the axes the bottom margin that holds tick labels, the x
// label and the legend rows without overlap (gnuplot does not reserve room for the x label when
// the key is below). `plot_width_px` is the approximate width of the axes.
std::string key_command(const Subplot& sp, double plot_width_px) {
  const LegendPosition pos = effective_legend(sp);
  switch (pos) {
    case LegendPosition::kNone: return "unset key\n";
    case LegendPosition::kBelow: {
      std::size_t named = 0, longest = 0;
      for (const auto& s : sp.series) {
        if (s.name.empty()) continue;
        ++named;
        longest = std::max(longest, utf8_length(s.name));
      }
      // About 7.5 px per character at the 12-pt SVG font; each entry also has a 3-character
      // sample and spacing. Estimate conservatively: gnuplot may fit more columns, never fewer.
      const double entry_px = 7.5 * (static_cast<double>(longest) + 8.0);
      const std::size_t cols = std::clamp<std::size_t>(
          static_cast<std::size_t>(std::max(1.0, plot_width_px / entry_px)), 1, named);
      const std::size_t rows = (named + cols - 1) / cols;
      const double bmargin = (sp.xlabel.empty() ? 2.2 : 3.4) + 1.15 * static_cast<double>(rows) + 0.4;
      return fmt::format(
          "set key outside below center horizontal reverse Left samplen 3 spacing 1.1 maxcols {} "
          "nobox noopaque\nset bmargin {:.1f}\n",
          cols, bmargin);
    }
    case LegendPosition::kOutsideRight:
      return "set key outside right top vertical reverse Left samplen 3 spacing 1.1 nobox noopaque\n";
    case LegendPosition::kInsideTopRight:
      return "set key inside top right vertical noreverse Right samplen 3 box lc rgb \"#bfbfbf\" opaque\n";
    case LegendPosition::kInsideTopLeft:
      return "set key inside top left vertical reverse Left samplen 3 box lc rgb \"#bfbfbf\" opaque\n";
    case LegendPosition::kInsideBottomRight:
      return "set key inside bottom right vertical noreverse Right samplen 3 box lc rgb \"#bfbfbf\" opaque\n";
    case LegendPosition::kInsideBottomLeft:
      return "set key inside bottom left vertical reverse Left samplen 3 box lc rgb \"#bfbfbf\" opaque\n";
    case LegendPosition::kAuto: break;
  }
  return "unset key\n";
}

// Characters needed left of the axes for y tick labels and the rotated y label, estimated from
// the printed length of the range ends (3 significant digits, as gnuplot's "% h" prints ticks).
double left_margin_chars(const Subplot& sp, const Range& y) {
  std::size_t digits = 1;
  for (double v : {y.min, y.max, 0.5 * (y.min + y.max)}) {
    digits = std::max(digits, fmt::format("{:.3g}", v).size());
  }
  if (sp.log_y) digits = 6;
  return static_cast<double>(digits) + 1.0 + (sp.ylabel.empty() ? 1.0 : 3.2);
}

std::string series_clause(const Series& s, std::size_t block, std::size_t index_in_subplot,
                          const std::string& color, bool three_d, const std::string& data_file,
                          TextMarkup markup) {
  std::string using_cols = three_d ? "1:2:3" : "1:2";
  std::string with;
  const std::string lc = fmt::format("lc rgb \"{}\"", color);
  switch (s.style) {
    case SeriesStyle::kLine:
    case SeriesStyle::kDashed:
    case SeriesStyle::kDotted:
      with = fmt::format("with lines lw {} dt {} {}", s.line_width, dash_code(s.style), lc);
      break;
    case SeriesStyle::kPoints:
      with = fmt::format("with points pt {} ps {} lw {} {}", marker_code(s.marker, index_in_subplot),
                         s.marker_size, s.line_width, lc);
      break;
    case SeriesStyle::kLinePoints:
      with = fmt::format("with linespoints lw {} pt {} ps {} pi -1 {}", s.line_width,
                         marker_code(s.marker, index_in_subplot), s.marker_size, lc);
      break;
    case SeriesStyle::kStep:
      with = fmt::format("with steps lw {} {}", s.line_width, lc);
      break;
    case SeriesStyle::kBars:
      using_cols = fmt::format("1:2:({})", num(s.bar_width));
      with = fmt::format("with boxes fs solid 0.85 border lc rgb \"#404040\" lw 0.5 fc rgb \"{}\"", color);
      break;
  }
  const std::string title = s.name.empty() ? "notitle" : "title " + quote(s.name, markup);
  return fmt::format("{} index {} using {} {} {}", quote(data_file, TextMarkup::kEnhanced), block,
                     using_cols, with, title);
}

}  // namespace

const std::vector<std::string>& color_cycle() {
  static const std::vector<std::string> colors = {"#0072BD", "#D95319", "#EDB120", "#7E2F8E",
                                                  "#77AC30", "#4DBEEE", "#A2142F", "#000000"};
  return colors;
}

void validate_figure(const Figure& fig) {
  if (fig.subplots.empty()) {
    throw InputError(fmt::format("figure \"{}\" has no subplots", fig.title));
  }
  if (fig.columns < 1) throw InputError(fmt::format("figure \"{}\": columns must be ≥ 1", fig.title));
  if (fig.width_px < 100 || fig.width_px > 10000 || fig.height_px < 0 || fig.height_px > 10000 ||
      (fig.height_px != 0 && fig.height_px < 100)) {
    throw InputError(fmt::format("figure \"{}\": size {}x{} px is out of [100, 10000]", fig.title,
                                 fig.width_px, fig.height_px));
  }
  for (std::size_t i = 0; i < fig.subplots.size(); ++i) {
    const Subplot& sp = fig.subplots[i];
    const std::string w = where(fig, i);
    if (sp.series.empty()) throw InputError(w + ": has no series (an empty plot is not drawn)");
    if (sp.three_d && (sp.log_x || sp.log_y)) throw InputError(w + ": 3-D plots have no log axes");
    check_range(sp.xrange, "x", w, sp.log_x);
    check_range(sp.yrange, "y", w, sp.log_y);
    check_range(sp.zrange, "z", w, false);
    for (std::size_t k = 0; k < sp.series.size(); ++k) {
      const Series& s = sp.series[k];
      const std::string ws = where(fig, i, &s, k);
      if (s.x.empty() || s.y.empty()) throw InputError(ws + ": has no data points");
      if (s.x.size() != s.y.size()) {
        throw InputError(fmt::format("{}: x has {} values but y has {}", ws, s.x.size(), s.y.size()));
      }
      if (sp.three_d && s.z.size() != s.x.size()) {
        throw InputError(fmt::format("{}: a 3-D series needs z with {} values, has {}", ws,
                                     s.x.size(), s.z.size()));
      }
      if (!sp.three_d && !s.z.empty()) throw InputError(ws + ": z given in a 2-D subplot");
      if (sp.three_d && s.style == SeriesStyle::kBars) throw InputError(ws + ": bars in a 3-D subplot");
      if (s.style == SeriesStyle::kBars && sp.log_y) throw InputError(ws + ": bars on a log y axis");
      check_values(s.x, "x", ws, sp.log_x);
      check_values(s.y, "y", ws, sp.log_y);
      check_values(s.z, "z", ws, false);
      if (!s.color.empty() && !is_color(s.color)) {
        throw InputError(fmt::format("{}: color \"{}\" is not #rrggbb", ws, s.color));
      }
      if (!(s.line_width > 0.0 && s.line_width < 50.0) || !(s.marker_size > 0.0 && s.marker_size < 50.0) ||
          !(s.bar_width > 0.0) || !std::isfinite(s.bar_width)) {
        throw InputError(ws + ": line_width, marker_size and bar_width must be positive");
      }
    }
    for (const auto& r : sp.reference_lines) {
      const bool log = r.axis == ReferenceLine::Axis::kX ? sp.log_x : sp.log_y;
      if (!std::isfinite(r.value) || (log && r.value <= 0.0)) {
        throw InputError(fmt::format("{}: reference line at {} cannot be drawn", w, r.value));
      }
      if (!is_color(r.color)) throw InputError(fmt::format("{}: color \"{}\" is not #rrggbb", w, r.color));
      if (sp.three_d) throw InputError(w + ": reference lines are for 2-D subplots");
    }
    for (const auto& a : sp.annotations) {
      if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(a.dx_chars) ||
          !std::isfinite(a.dy_chars) || (sp.log_x && a.x <= 0.0) || (sp.log_y && a.y <= 0.0)) {
        throw InputError(fmt::format("{}: annotation \"{}\" has a position that cannot be drawn", w, a.text));
      }
      if (sp.three_d) throw InputError(w + ": annotations are for 2-D subplots");
    }
    for (const auto& t : sp.xticks) {
      if (!std::isfinite(t.value)) throw InputError(w + ": an x tick is not finite");
    }
  }
}

namespace {

// Indices of the points of `s` handed to gnuplot (see gnuplot_data).
std::vector<std::size_t> thinned(const Series& s, bool three_d, std::size_t max_points) {
  const std::size_t n = s.x.size();
  if (max_points > 0) max_points = std::max<std::size_t>(max_points, 16);
  std::vector<std::size_t> idx;
  if (s.style == SeriesStyle::kStep && n > 2) {
    idx.push_back(0);
    for (std::size_t k = 1; k + 1 < n; ++k) {
      if (!(s.y[k] == s.y[k - 1] && s.y[k] == s.y[k + 1])) idx.push_back(k);
    }
    idx.push_back(n - 1);
  } else {
    idx.resize(n);
    for (std::size_t k = 0; k < n; ++k) idx[k] = k;
  }
  if (max_points == 0 || idx.size() <= max_points) return idx;
  const bool monotone = std::is_sorted(s.x.begin(), s.x.end());
  const bool points_only = s.style == SeriesStyle::kPoints || s.style == SeriesStyle::kBars;
  std::vector<std::size_t> out;
  if (!three_d && monotone && !points_only && max_points >= 8) {
    const std::size_t buckets = max_points / 4;
    const std::size_t m = idx.size();
    for (std::size_t b = 0; b < buckets; ++b) {
      const std::size_t lo = b * m / buckets, hi = (b + 1) * m / buckets;  // [lo, hi)
      if (lo >= hi) continue;
      std::size_t imin = lo, imax = lo;
      for (std::size_t j = lo; j < hi; ++j) {
        if (s.y[idx[j]] < s.y[idx[imin]]) imin = j;
        if (s.y[idx[j]] > s.y[idx[imax]]) imax = j;
      }
      std::size_t keep[4] = {lo, std::min(imin, imax), std::max(imin, imax), hi - 1};
      for (std::size_t j : keep) {
        if (out.empty() || out.back() != idx[j]) out.push_back(idx[j]);
      }
    }
  } else {
    const std::size_t stride = (idx.size() + max_points - 2) / (max_points - 1);
    for (std::size_t j = 0; j < idx.size(); j += std::max<std::size_t>(stride, 1)) out.push_back(idx[j]);
    if (out.back() != idx.back()) out.push_back(idx.back());
  }
  return out;
}

}  // namespace

std::string gnuplot_data(const Figure& fig, std::size_t max_points) {
  std::string d;
  bool first = true;
  for (const auto& sp : fig.subplots) {
    for (const auto& s : sp.series) {
      if (!first) d += "\n\n";
      first = false;
      for (std::size_t k : thinned(s, sp.three_d, max_points)) {
        d += num(s.x[k]);
        d += ' ';
        d += num(s.y[k]);
        if (sp.three_d) {
          d += ' ';
          d += num(s.z[k]);
        }
        d += '\n';
      }
    }
  }
  return d;
}

std::string figure_csv(const Figure& fig) {
  validate_figure(fig);
  const bool any3d = std::any_of(fig.subplots.begin(), fig.subplots.end(),
                                 [](const Subplot& sp) { return sp.three_d; });
  auto csv_field = [](const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) {
      if (c == '"') q += '"';
      q += c;
    }
    return q + "\"";
  };
  std::string out = any3d ? "subplot,series,x,y,z\n" : "subplot,series,x,y\n";
  for (std::size_t i = 0; i < fig.subplots.size(); ++i) {
    const auto& sp = fig.subplots[i];
    for (std::size_t k = 0; k < sp.series.size(); ++k) {
      const auto& s = sp.series[k];
      const std::string name = csv_field(series_label(s, k));
      for (std::size_t p = 0; p < s.x.size(); ++p) {
        out += fmt::format("{},{},{},{}", i + 1, name, num(s.x[p]), num(s.y[p]));
        if (any3d) {
          out += ',';
          if (sp.three_d) out += num(s.z[p]);
        }
        out += '\n';
      }
    }
  }
  return out;
}

std::string gnuplot_commands(const Figure& fig, const std::string& data_file) {
  validate_figure(fig);
  const auto mk = fig.markup;
  const int n = static_cast<int>(fig.subplots.size());
  const int cols = std::min(fig.columns, n);
  const int rows = (n + cols - 1) / cols;
  std::string g;
  g += "set encoding utf8\n";
  g += "set datafile separator whitespace\n";
  g += fmt::format("set multiplot layout {},{} rowsfirst title {} font \",14\"\n", rows, cols,
                   quote(fig.title, mk));
  // Subplots of a figure share one left margin (aligned axes, as in MATLAB), wide enough for the
  // widest tick labels of any of them.
  double lmargin = 8.0;
  for (const auto& sp : fig.subplots) {
    if (!sp.three_d) lmargin = std::max(lmargin, left_margin_chars(sp, data_ranges(sp).y));
  }
  const double plot_width_px = fig.width_px / static_cast<double>(cols) - 7.5 * (lmargin + 3.0);
  std::size_t block = 0;
  for (const auto& sp : fig.subplots) {
    const AxisRanges r = data_ranges(sp);
    g += "unset arrow\nunset label\nunset logscale\nunset object\nset size noratio\n";
    g += "unset lmargin\nunset rmargin\nunset tmargin\nunset bmargin\n";
    if (!sp.three_d) {
      g += fmt::format("set lmargin {:.1f}\n", lmargin);
      if (effective_legend(sp) != LegendPosition::kOutsideRight) g += "set rmargin 4\n";
    }
    g += "set border lw 1 lc rgb \"#262626\"\n";
    g += "set tics nomirror out scale 0.6\nset mxtics default\nset mytics default\n";
    g += "set xtics autofreq\nset ytics autofreq\nset ztics autofreq\n";
    g += "set format x \"% h\"\nset format y \"% h\"\nset format z \"% h\"\n";
    g += "set title " + quote(sp.title, mk) + " font \",12\"\n";
    g += "set xlabel " + quote(sp.xlabel, mk) + "\n";
    g += "set ylabel " + quote(sp.ylabel, mk) + "\n";
    g += "set zlabel " + quote(sp.zlabel, mk) + (sp.three_d ? " rotate parallel\n" : "\n");
    if (sp.three_d) {
      g += "set grid xtics ytics ztics back lt 1 lw 1 lc rgb \"#dddddd\"\n";
      g += "set xyplane relative 0\n";
      g += fmt::format("set view {},{},1,1\n", sp.view_rot_x_deg, sp.view_rot_z_deg);
      g += sp.equal_aspect ? "set view equal xyz\n" : "set view noequal\n";
    } else {
      // Custom x ticks label categories (bars): no vertical grid lines through the bars.
      g += sp.xticks.empty() ? "set grid xtics ytics back lt 1 lw 1 lc rgb \"#dddddd\"\n"
                             : "set grid noxtics ytics back lt 1 lw 1 lc rgb \"#dddddd\"\n";
      g += "set view noequal\n";
      if (sp.equal_aspect) g += "set size ratio -1\n";
    }
    if (sp.log_x) g += "set logscale x 10\nset format x \"10^{%T}\"\n";
    if (sp.log_y) g += "set logscale y 10\nset format y \"10^{%T}\"\n";
    g += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", num(r.x.min), num(r.x.max),
                     num(r.y.min), num(r.y.max));
    if (sp.three_d) g += fmt::format("set zrange [{}:{}]\n", num(r.z.min), num(r.z.max));
    if (!sp.xticks.empty()) {
      g += "set xtics (";
      for (std::size_t k = 0; k < sp.xticks.size(); ++k) {
        if (k) g += ", ";
        // Tick labels are format strings in gnuplot: a literal % is written %%.
        std::string text;
        for (char c : sp.xticks[k].text) {
          text += c;
          if (c == '%') text += '%';
        }
        g += quote(text, mk) + " " + num(sp.xticks[k].value);
      }
      g += ") scale 0\n";
    }
    for (const auto& ref : sp.reference_lines) {
      const int dt = dash_code(ref.style);
      if (ref.axis == ReferenceLine::Axis::kX) {
        g += fmt::format("set arrow from first {}, graph 0 to first {}, graph 1 nohead back lw 1 dt {} lc rgb \"{}\"\n",
                         num(ref.value), num(ref.value), dt, ref.color);
      } else {
        g += fmt::format("set arrow from graph 0, first {} to graph 1, first {} nohead back lw 1 dt {} lc rgb \"{}\"\n",
                         num(ref.value), num(ref.value), dt, ref.color);
      }
    }
    for (const auto& a : sp.annotations) {
      g += fmt::format("set label {} at first {}, first {} offset char {},{} front font \",10\"{}\n",
                       quote(a.text, mk), num(a.x), num(a.y), a.dx_chars, a.dy_chars,
                       a.dot ? " point pt 7 ps 0.7 lc rgb \"#262626\"" : "");
    }
    g += key_command(sp, plot_width_px);
    g += sp.three_d ? "splot " : "plot ";
    std::size_t auto_color = 0;
    for (std::size_t k = 0; k < sp.series.size(); ++k) {
      const auto& s = sp.series[k];
      std::string color = s.color;
      if (color.empty()) color = color_cycle()[auto_color++ % color_cycle().size()];
      if (k) g += ", \\\n     ";
      g += series_clause(s, block++, k, color, sp.three_d, data_file, mk);
    }
    g += "\n";
  }
  g += "unset multiplot\n";
  return g;
}

namespace {

std::string gnuplot_program(const RenderOptions& opt) {
  if (!opt.gnuplot.empty()) return opt.gnuplot;
  if (const char* env = std::getenv("QUADLAB_GNUPLOT"); env != nullptr && *env != '\0') return env;
  return "gnuplot";
}

std::string tail_lines(const std::string& s, std::size_t max_chars) {
  std::string t = s.size() > max_chars ? "…" + s.substr(s.size() - max_chars) : s;
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  return t;
}

}  // namespace

std::string gnuplot_version(const RenderOptions& opt) {
  try {
    detail::TempDir tmp("quadlab-gpv-");
    const auto r = detail::run_process({gnuplot_program(opt), "--version"}, 10.0, tmp.path());
    if (!r.started || r.timed_out || r.exit_code != 0) return {};
    return tail_lines(r.out, 200);
  } catch (const std::exception&) {
    return {};
  }
}

RenderedFigure render_figure(const Figure& fig, const std::filesystem::path& stem,
                             const RenderOptions& opt) {
  namespace fs = std::filesystem;
  validate_figure(fig);
  if (stem.empty() || stem.filename().empty()) throw InputError("render_figure: empty output path");
  if (!(opt.timeout_s > 0.0) || !(opt.png_scale > 0.0 && opt.png_scale <= 8.0)) {
    throw InputError("render_figure: timeout_s must be > 0 and png_scale in (0, 8]");
  }
  RenderedFigure out;
  out.title = fig.title;
  const auto with_ext = [&](const char* ext) { return fs::path(stem.string() + ext); };

  if (opt.svg || opt.png) {
    detail::TempDir tmp("quadlab-fig-");
    const fs::path data = tmp.path() / "data.dat";
    const fs::path script = tmp.path() / "figure.gp";
    const fs::path svg = tmp.path() / "figure.svg";
    const fs::path png = tmp.path() / "figure.png";
    io::write_file_atomic(data, gnuplot_data(fig, opt.max_points_per_series));

    const int rows = (static_cast<int>(fig.subplots.size()) + std::min<int>(fig.columns, static_cast<int>(fig.subplots.size())) - 1) /
                     std::min<int>(fig.columns, static_cast<int>(fig.subplots.size()));
    const int height = fig.height_px > 0 ? fig.height_px : 80 + 320 * rows;
    const std::string body = gnuplot_commands(fig, data.string());
    std::string gp = "# generated by quadlab report::render_figure\n";
    if (opt.svg) {
      gp += fmt::format("set terminal svg size {},{} fixed enhanced font \"sans-serif,12\" "
                        "linewidth 1 rounded background \"#ffffff\"\n",
                        fig.width_px, height);
      gp += "set output " + quote(svg.string(), TextMarkup::kEnhanced) + "\n" + body + "unset output\n";
    }
    if (opt.png) {
      gp += fmt::format("set terminal pngcairo size {},{} enhanced font \"sans-serif,{}\" "
                        "linewidth {} rounded background \"#ffffff\"\n",
                        static_cast<int>(std::lround(fig.width_px * opt.png_scale)),
                        static_cast<int>(std::lround(height * opt.png_scale)),
                        num(9.0 * opt.png_scale), num(opt.png_scale));
      gp += "set output " + quote(png.string(), TextMarkup::kEnhanced) + "\n" + body + "unset output\n";
    }
    io::write_file_atomic(script, gp);

    const std::string program = gnuplot_program(opt);
    const auto r = detail::run_process({program, script.string()}, opt.timeout_s, tmp.path());
    if (!r.started) {
      throw NumericalError(fmt::format(
          "cannot run gnuplot (\"{}\": {}); install it with scripts/install-deps.sh "
          "(Debian package gnuplot-nox) or set QUADLAB_GNUPLOT",
          program, r.start_error));
    }
    if (r.timed_out) {
      throw NumericalError(fmt::format("gnuplot did not finish figure \"{}\" within {} s and was stopped",
                                       fig.title, opt.timeout_s));
    }
    if (r.exit_code != 0) {
      throw NumericalError(fmt::format("gnuplot failed on figure \"{}\" (exit status {}): {}",
                                       fig.title, r.exit_code, tail_lines(r.err, 2000)));
    }
    if (opt.svg) {
      std::string content = detail::read_file_bytes(svg);
      if (content.size() < 200 || content.find("<svg") == std::string::npos ||
          content.find("</svg>") == std::string::npos) {
        throw NumericalError(fmt::format("gnuplot wrote no complete SVG for figure \"{}\"", fig.title));
      }
      out.svg = with_ext(".svg");
      io::write_file_atomic(out.svg, content);
    }
    if (opt.png) {
      std::string content = detail::read_file_bytes(png);
      static const char sig[] = "\x89PNG\r\n\x1a\n";
      if (content.size() < 100 || content.compare(0, 8, std::string(sig, 8)) != 0) {
        throw NumericalError(fmt::format("gnuplot wrote no valid PNG for figure \"{}\"", fig.title));
      }
      out.png = with_ext(".png");
      io::write_file_atomic(out.png, content);
    }
  }
  if (opt.csv) {
    out.csv = with_ext(".csv");
    io::write_file_atomic(out.csv, figure_csv(fig));
  }
  return out;
}

}  // namespace quadlab::report
