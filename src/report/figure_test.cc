#include "quadlab/report/figure.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

#include "quadlab/core/error.h"
#include "quadlab/lti/step_info.h"
#include "quadlab/report/plots.h"
#include "report/figure_check.h"
#include "report/xml_check.h"

namespace quadlab::report {
namespace {

// Number of <path> elements whose d attribute starts with a move and a line: "M<x>,<y> L".
std::size_t count_data_paths(const std::string& svg) {
  const auto number = [&](std::size_t& p) {
    const std::size_t start = p;
    while (p < svg.size() && (std::isdigit(static_cast<unsigned char>(svg[p])) || svg[p] == '.')) ++p;
    return p > start;
  };
  std::size_t n = 0;
  for (std::size_t pos = svg.find("<path"); pos != std::string::npos; pos = svg.find("<path", pos + 1)) {
    const std::size_t end = svg.find('>', pos);
    std::size_t p = svg.find(" d='M", pos);
    if (p == std::string::npos || (end != std::string::npos && p > end)) continue;
    p += 5;
    if (number(p) && p < svg.size() && svg[p] == ',' && number(++p) && svg.compare(p, 2, " L") == 0) ++n;
  }
  return n;
}

namespace fs = std::filesystem;

fs::path out_dir() {
  const fs::path d = fs::current_path() / "report_test_out";
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) v[static_cast<std::size_t>(k)] = a + (b - a) * k / (n - 1);
  return v;
}

// Parses the CSV written by figure_csv back into
// (subplot, series) → points, to compare with the figure's data exactly.
struct CsvRow {
  int subplot;
  std::string series;
  double x, y;
  std::string z;
};
std::vector<CsvRow> parse_csv(const std::string& text, std::string* header) {
  std::vector<CsvRow> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  *header = line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cur;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else if (c == '"') {
          quoted = false;
        } else {
          cur += c;
        }
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        f.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    f.push_back(cur);
    EXPECT_GE(f.size(), 4u) << line;
    if (f.size() < 4) continue;
    rows.push_back({std::stoi(f[0]), f[1], std::stod(f[2]), std::stod(f[3]), f.size() > 4 ? f[4] : ""});
  }
  return rows;
}

// Checks every file of a rendered figure: well-formed SVG with one plotted group per series and
// path data, a PNG with the signature and a plausible size, and a CSV equal to the data.
void check_rendered(const Figure& fig, const RenderedFigure& r) {
  ASSERT_TRUE(fs::exists(r.svg)) << r.svg;
  ASSERT_TRUE(fs::exists(r.png)) << r.png;
  ASSERT_TRUE(fs::exists(r.csv)) << r.csv;

  const std::string svg = slurp(r.svg);
  EXPECT_EQ(quadlab::testing::xml_wellformed_error(svg), "") << r.svg;
  std::size_t n_series = 0;
  for (const auto& sp : fig.subplots) n_series += sp.series.size();
  // gnuplot puts each plotted series in <g id="gnuplot_plot_N..."> (N restarts per subplot).
  const std::regex plot_group("id=\"gnuplot_plot_[0-9]+[a-z]*\"");
  const auto groups = std::distance(std::sregex_iterator(svg.begin(), svg.end(), plot_group),
                                    std::sregex_iterator());
  EXPECT_EQ(static_cast<std::size_t>(groups), n_series) << r.svg;
  // The plotted data are drawn as path elements with move/line commands (d='M x,y L ...). A plain
  // scan, not std::regex: libstdc++'s regex recurses once per character of a [^>]* run, and a
  // data path of thousands of points overflows the stack under AddressSanitizer.
  EXPECT_GE(count_data_paths(svg), 1u) << r.svg;
  EXPECT_NE(svg.find("width=\"" + std::to_string(fig.width_px) + "\""), std::string::npos);

  const std::string png = slurp(r.png);
  ASSERT_GE(png.size(), 8u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(png.size(), 8000u) << "a PNG of a real plot is more than a few kB";
  // IHDR: width and height (big-endian) right after the signature and chunk header.
  auto be32 = [&](std::size_t off) {
    return (static_cast<unsigned>(static_cast<unsigned char>(png[off])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[off + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[off + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(png[off + 3]));
  };
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(16), static_cast<unsigned>(fig.width_px));

  std::string header;
  const auto rows = parse_csv(slurp(r.csv), &header);
  const bool any3d = std::any_of(fig.subplots.begin(), fig.subplots.end(), [](const Subplot& s) { return s.three_d; });
  EXPECT_EQ(header, any3d ? "subplot,series,x,y,z" : "subplot,series,x,y");
  std::size_t k = 0;
  for (std::size_t i = 0; i < fig.subplots.size(); ++i) {
    for (std::size_t j = 0; j < fig.subplots[i].series.size(); ++j) {
      const auto& s = fig.subplots[i].series[j];
      const std::string name = s.name.empty() ? "series " + std::to_string(j + 1) : s.name;
      for (std::size_t p = 0; p < s.x.size(); ++p, ++k) {
        ASSERT_LT(k, rows.size());
        EXPECT_EQ(rows[k].subplot, static_cast<int>(i + 1));
        EXPECT_EQ(rows[k].series, name);
        EXPECT_EQ(rows[k].x, s.x[p]);  // 17 significant digits: exact round trip
        EXPECT_EQ(rows[k].y, s.y[p]);
        if (fig.subplots[i].three_d) {
          EXPECT_EQ(std::stod(rows[k].z), s.z[p]);
        }
      }
    }
  }
  EXPECT_EQ(k, rows.size());
}

Figure two_subplot_time_figure() {
  const auto t = linspace(0.0, 2.0, 401);
  std::vector<double> y1, y2, u;
  for (double tk : t) {
    y1.push_back(1.0 - std::exp(-3.0 * tk) * std::cos(5.0 * tk));
    y2.push_back(1.0 - std::exp(-2.0 * tk));
    u.push_back(tk < 1.0 ? 1300.0 + 50.0 * std::sin(8.0 * tk) : 1300.0);
  }
  Figure f;
  f.title = "Closed loop: angle and motor command (synthetic)";
  f.subplots.push_back(time_subplot(t, {{"θ, pole placement", y1}, {"θ, LQR", y2, SeriesStyle::kDashed},
                                        {"reference", std::vector<double>(t.size(), 1.0), SeriesStyle::kDotted, "#000000"}},
                                    "θ [deg]"));
  f.subplots.push_back(time_subplot(t, {{"PWM motor 4", u, SeriesStyle::kStep}}, "u [µs]"));
  return f;
}

TEST(Figure, TimeResponsesWithSubplotsRender) {
  const Figure f = two_subplot_time_figure();
  const auto r = render_figure(f, out_dir() / "time_responses");
  check_rendered(f, r);
  EXPECT_EQ(r.svg.filename(), "time_responses.svg");
  // The helper that study tests use agrees, and notices a missing or damaged file.
  EXPECT_EQ(quadlab::testing::figure_files_problem(out_dir() / "time_responses"), "");
  EXPECT_NE(quadlab::testing::figure_files_problem(out_dir() / "no_such_figure"), "");
  std::ofstream(out_dir() / "damaged.svg") << "<svg><g></svg>";
  EXPECT_NE(quadlab::testing::figure_files_problem(out_dir() / "damaged").find("does not match"), std::string::npos);
}

TEST(Figure, PoleZeroMapsRenderContinuousAndDiscrete) {
  ComplexVector open(2), closed(2), zeros(1), zpoles(2);
  open << Complex(0, 0), Complex(0, 0);
  closed << Complex(-13.333333, 9.095842), Complex(-13.333333, -9.095842);
  zeros << Complex(-40.0, 0.0);
  zpoles << Complex(0.871, 0.08), Complex(0.871, -0.08);
  const Figure fc = pole_zero_figure("Pole–zero map, s-plane", {{"open loop", open, {}, ""}, {"closed loop", closed, zeros, ""}},
                                     PlaneKind::kContinuous);
  check_rendered(fc, render_figure(fc, out_dir() / "pzmap_s"));
  ComplexVector zz(1);
  zz << Complex(-1.0, 0.0);
  const Figure fd = pole_zero_figure("Pole–zero map, z-plane (Ts = 0.01 s)", {{"Tustin", zpoles, zz, ""}}, PlaneKind::kDiscrete);
  check_rendered(fd, render_figure(fd, out_dir() / "pzmap_z"));
  // The discrete map draws the unit circle and keeps x and y at the same scale.
  EXPECT_EQ(fd.subplots[0].series[0].name, "unit circle");
  EXPECT_NE(gnuplot_commands(fd, "d.dat").find("set size ratio -1"), std::string::npos);
}

TEST(Figure, StepResponseWithMetricMarkersRenders) {
  // Second-order response with the thesis's closed-loop poles (ωn 16.14, ζ 0.826).
  const double wn = 16.140388, z = 0.8260851, wd = wn * std::sqrt(1 - z * z);
  const auto t = linspace(0.0, 0.6, 601);
  std::vector<double> y;
  for (double tk : t) {
    y.push_back(1.0 - std::exp(-z * wn * tk) * (std::cos(wd * tk) + z / std::sqrt(1 - z * z) * std::sin(wd * tk)));
  }
  StepMarkers m;
  m.rise_start_s = 0.0254;
  m.rise_end_s = 0.0254 + 0.159160;
  m.settling_s = 0.246086;
  m.peak_s = 0.345390;
  m.peak_value = 1.01;
  const Figure f = step_response_figure("Closed-loop step response", t, y, m, "θ / θref [-]");
  check_rendered(f, render_figure(f, out_dir() / "step_markers"));
  // The legend carries the metric values.
  const auto& names = f.subplots[0].series;
  ASSERT_EQ(names.size(), 5u);
  EXPECT_EQ(names[2].name, "rise 10–90 % 0.1592 s");
  EXPECT_EQ(names[3].name, "settling (2 %) 0.2461 s");
  EXPECT_EQ(names[4].name, "peak 1.01 at 0.3454 s, overshoot 1 %");
}

// The legend's overshoot follows lti::step_info's convention, 100·max(0, s·(peak − yf))/|Δ|: a
// response that stays below its final value (the hover study's φ, θ steps peak at 0.99622) has
// 0 % overshoot, not −0.378 %; a negative step that goes beyond its final value has a positive one.
TEST(Figure, StepMarkersOvershootIsStepInfosOvershoot) {
  const auto t = linspace(0.0, 3.0, 301);
  struct Case {
    double y0, yf;
    std::vector<double> y;
  };
  std::vector<Case> cases(2);
  cases[0] = {0.0, 1.0, {}};
  for (double tk : t) cases[0].y.push_back(0.99622 * (1.0 - std::exp(-3.0 * tk)));  // never reaches 1
  cases[1] = {1.0, 0.0, {}};
  // Underdamped fall from 1 to 0 (ζ = 0.55): it dips below 0 by e^{−2π/3} ≈ 12 %.
  for (double tk : t) cases[1].y.push_back(std::exp(-2.0 * tk) * (std::cos(3.0 * tk) + 2.0 / 3.0 * std::sin(3.0 * tk)));
  const char* expected[2] = {"overshoot 0 %", nullptr};
  for (int c = 0; c < 2; ++c) {
    const Case& k = cases[c];
    Eigen::Map<const Eigen::VectorXd> tv(t.data(), static_cast<Eigen::Index>(t.size()));
    Eigen::Map<const Eigen::VectorXd> yv(k.y.data(), static_cast<Eigen::Index>(k.y.size()));
    lti::DataStepInfoOptions o;
    o.y_initial = k.y0;
    o.y_final = k.yf;
    o.step_time_s = 0.0;
    const lti::StepInfo si = lti::step_info(tv, yv, o);
    ASSERT_TRUE(si.peak && si.peak_time_s && si.overshoot_percent);
    StepMarkers m;
    m.initial_value = k.y0;
    m.final_value = k.yf;
    m.peak_s = si.peak_time_s;
    m.peak_value = k.y0 + (k.yf > k.y0 ? 1.0 : -1.0) * *si.peak;  // y at the peak
    const Subplot sp = step_subplot(t, k.y, m, "response", "y");
    const std::string legend = sp.series.back().name;
    EXPECT_NE(legend.find(fmt::format("overshoot {:.3g} %", *si.overshoot_percent)), std::string::npos)
        << legend << " vs step_info " << *si.overshoot_percent;
    if (expected[c]) {
      EXPECT_NE(legend.find(expected[c]), std::string::npos) << legend;
    }
    if (c == 1) {
      EXPECT_GT(*si.overshoot_percent, 1.0) << legend;  // the negative step does overshoot
    }
  }
}

TEST(Figure, Trajectory3DWithReferenceRenders) {
  Path3 ref{"reference", {}, {}, {}}, act{"flown", {}, {}, {}};
  for (double t : linspace(0.0, 60.0, 600)) {
    ref.x.push_back(std::sin(0.1 * t));
    ref.y.push_back(std::sin(0.1 * t + std::numbers::pi / 2));
    ref.z.push_back(0.3 * t);
    const double lag = 0.34;
    act.x.push_back(std::sin(0.1 * (t - lag)) * (1 - std::exp(-t)));
    act.y.push_back(std::sin(0.1 * (t - lag) + std::numbers::pi / 2) * (1 - std::exp(-t)));
    act.z.push_back(std::max(0.0, 0.3 * (t - 0.45)));
  }
  const Figure f = trajectory_figure("Helix (eq. 4.2)", act, ref);
  check_rendered(f, render_figure(f, out_dir() / "trajectory3d"));
  EXPECT_NE(gnuplot_commands(f, "d.dat").find("splot "), std::string::npos);
}

TEST(Figure, BarComparisonAndLogAxesRender) {
  const Figure bars = bar_comparison_figure(
      "Controllers compared", {"rise time [s]", "settling time [s]", "overshoot [%/10]"},
      {{"pole placement", {0.159, 0.246, 0.1}}, {"LQR", {0.21, 0.35, 0.0}}, {"PID", {0.12, 0.9, 0.8}}},
      "value");
  check_rendered(bars, render_figure(bars, out_dir() / "bars"));

  Figure bode;
  bode.title = "Magnitude (log axes)";
  Subplot sp;
  sp.xlabel = "ω [rad/s]";
  sp.ylabel = "|G(jω)| [-]";
  sp.log_x = sp.log_y = true;
  Series s;
  s.name = "|G|";
  for (double e : linspace(-1.0, 3.0, 200)) {
    const double w = std::pow(10.0, e);
    s.x.push_back(w);
    s.y.push_back(260.5 / std::hypot(260.5 - w * w, 26.67 * w));
  }
  sp.series.push_back(s);
  bode.subplots.push_back(sp);
  check_rendered(bode, render_figure(bode, out_dir() / "log_axes"));
  EXPECT_NE(gnuplot_commands(bode, "d.dat").find("set logscale x 10"), std::string::npos);
}

TEST(Figure, ConstantSeriesIsPaddedNotFlatOnTheFrame) {
  Figure f;
  f.title = "constant";
  Subplot sp;
  sp.series.push_back({"c", {0.0, 1.0, 2.0}, {5.0, 5.0, 5.0}});
  f.subplots.push_back(sp);
  const std::string g = gnuplot_commands(f, "d.dat");
  EXPECT_NE(g.find("set yrange [4.5:5.5]"), std::string::npos) << g;
  EXPECT_NE(g.find("set xrange [0:2]"), std::string::npos) << g;
  f.subplots[0].series[0].y = {0.0, 0.0, 0.0};
  EXPECT_NE(gnuplot_commands(f, "d.dat").find("set yrange [-1:1]"), std::string::npos);
  // A varying series gets 5 % of its span on each side.
  f.subplots[0].series[0].y = {0.0, 10.0, 5.0};
  EXPECT_NE(gnuplot_commands(f, "d.dat").find("set yrange [-0.5:10.5]"), std::string::npos);
}

RenderOptions svg_only() {
  RenderOptions o;
  o.png = false;
  o.csv = false;
  return o;
}

TEST(Figure, PlainTextIsEscapedForGnuplot) {
  Figure f;
  f.title = "K_11 ^ {x} \"q\" back\\slash";
  Subplot sp;
  sp.xlabel = "t [s]";
  sp.series.push_back({"motor_4", {0.0, 1.0}, {0.0, 1.0}});
  f.subplots.push_back(sp);
  const auto r = render_figure(f, out_dir() / "escaping", svg_only());
  const std::string svg = slurp(r.svg);
  EXPECT_EQ(quadlab::testing::xml_wellformed_error(svg), "");
  EXPECT_NE(svg.find("K_11 ^ {x} \"q\" back\\slash"), std::string::npos) << "title text in the SVG";
  EXPECT_NE(svg.find("motor_4"), std::string::npos);
  EXPECT_TRUE(r.png.empty());
  EXPECT_TRUE(r.csv.empty());
}

TEST(Figure, EmptyOrNonFiniteDataIsAnInputErrorNotAnEmptyPlot) {
  auto fig_with = [](Series s) {
    Figure f;
    f.title = "bad";
    Subplot sp;
    sp.series.push_back(std::move(s));
    f.subplots.push_back(std::move(sp));
    return f;
  };
  const fs::path stem = out_dir() / "must_not_exist";
  auto expect_input_error = [&](const Figure& f, const std::string& fragment) {
    try {
      render_figure(f, stem);
      FAIL() << "expected InputError containing " << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(stem.string() + ".svg"));
    EXPECT_FALSE(fs::exists(stem.string() + ".csv"));
  };
  expect_input_error(fig_with({"empty", {}, {}}), "series \"empty\": has no data points");
  expect_input_error(fig_with({"nan", {0.0, 1.0}, {0.0, std::nan("")}}), "y[1] is nan");
  expect_input_error(fig_with({"inf", {0.0, INFINITY}, {0.0, 1.0}}), "x[1] is inf");
  expect_input_error(fig_with({"short", {0.0, 1.0}, {0.0}}), "x has 2 values but y has 1");
  Figure no_series;
  no_series.title = "nothing";
  no_series.subplots.emplace_back();
  expect_input_error(no_series, "subplot 1: has no series");
  expect_input_error(Figure{}, "has no subplots");
  Figure log = fig_with({"neg", {1.0, 2.0}, {-1.0, 1.0}});
  log.subplots[0].log_y = true;
  expect_input_error(log, "cannot be shown on a logarithmic axis");
  Figure color = fig_with({"c", {1.0, 2.0}, {1.0, 1.0}});
  color.subplots[0].series[0].color = "red";
  expect_input_error(color, "is not #rrggbb");
  EXPECT_THROW(time_subplot({0.0, 1.0}, {{"y", {1.0}}}, "y"), InputError);
  EXPECT_THROW(pole_zero_subplot({{"none", {}, {}, ""}}, PlaneKind::kContinuous), InputError);
}

// Rows of block `block` of a gnuplot data file (blocks separated by two blank lines).
std::vector<std::pair<double, double>> data_block(const std::string& data, std::size_t block) {
  std::vector<std::pair<double, double>> rows;
  std::size_t b = 0, pos = 0;
  while (b < block) {
    pos = data.find("\n\n\n", pos);
    if (pos == std::string::npos) return rows;
    pos += 3;
    ++b;
  }
  std::istringstream in(data.substr(pos, data.find("\n\n\n", pos) - pos));
  double x, y;
  while (in >> x >> y) rows.emplace_back(x, y);
  return rows;
}

TEST(Figure, LongSeriesAreThinnedForGnuplotButNotInTheCsv) {
  const int n = 100000;
  std::vector<double> t(n), y(n), u(n);
  for (int k = 0; k < n; ++k) {
    t[k] = 1e-4 * k;
    y[k] = std::sin(2.0 * std::numbers::pi * t[k]) + (k == 54321 ? 3.0 : 0.0);  // one-sample spike
    u[k] = std::floor(t[k]);  // a staircase held over 10000 samples
  }
  Figure f;
  f.title = "long";
  f.subplots.push_back(time_subplot(t, {{"y", y}, {"u", u, SeriesStyle::kStep}}, "y [-]"));
  const std::string data = gnuplot_data(f, 4000);
  const auto line = data_block(data, 0);
  const auto step = data_block(data, 1);
  EXPECT_LE(line.size(), 4000u);
  EXPECT_GE(line.size(), 2000u);
  double ymax = -1e9, ymin = 1e9;
  for (const auto& [x, v] : line) {
    ymax = std::max(ymax, v);
    ymin = std::min(ymin, v);
  }
  EXPECT_EQ(ymax, y[54321]) << "the spike survives the thinning";
  EXPECT_EQ(ymin, *std::min_element(y.begin(), y.end()));
  EXPECT_EQ(line.front().first, t.front());
  EXPECT_EQ(line.back().first, t.back());
  // The staircase keeps exactly its corners: first, last, and both ends of each of the 9 jumps.
  EXPECT_EQ(step.size(), 2u + 2u * 9u);
  EXPECT_EQ(data_block(gnuplot_data(f), 0).size(), static_cast<std::size_t>(n));  // 0 = all points
  const auto r = render_figure(f, out_dir() / "long_series");
  std::string header;
  EXPECT_EQ(parse_csv(slurp(r.csv), &header).size(), 2u * n);
}

// A stand-in gnuplot (a shell script) for the failure paths.
fs::path fake_gnuplot(const std::string& name, const std::string& body) {
  const fs::path p = out_dir() / name;
  {
    std::ofstream o(p);
    o << "#!/bin/sh\n" << body << "\n";
  }
  ::chmod(p.c_str(), 0755);
  return p;
}

Figure tiny() {
  Figure f;
  f.title = "tiny";
  Subplot sp;
  sp.series.push_back({"a", {0.0, 1.0}, {0.0, 1.0}});
  f.subplots.push_back(sp);
  return f;
}

TEST(Figure, MissingFailingOrHangingGnuplotIsANumericalError) {
  RenderOptions opt;
  opt.gnuplot = "/nonexistent/bin/gnuplot";
  try {
    render_figure(tiny(), out_dir() / "no_gnuplot", opt);
    FAIL();
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot run gnuplot"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
  opt.gnuplot = fake_gnuplot("failing_gnuplot.sh", "echo 'line 3: unknown terminal' >&2; exit 1").string();
  try {
    render_figure(tiny(), out_dir() / "failing_gnuplot", opt);
    FAIL();
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown terminal"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exit status 1"), std::string::npos) << e.what();
  }
  opt.gnuplot = fake_gnuplot("silent_gnuplot.sh", "exit 0").string();
  EXPECT_THROW(render_figure(tiny(), out_dir() / "silent_gnuplot", opt), NumericalError);
  opt.gnuplot = fake_gnuplot("hanging_gnuplot.sh", "exec sleep 30").string();
  opt.timeout_s = 0.3;
  try {
    render_figure(tiny(), out_dir() / "hanging_gnuplot", opt);
    FAIL();
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("within 0.3 s"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out_dir() / "hanging_gnuplot.svg"));
  opt.gnuplot = "/nonexistent/bin/gnuplot";
  EXPECT_EQ(gnuplot_version(opt), "");
  EXPECT_EQ(gnuplot_version().rfind("gnuplot ", 0), 0u) << gnuplot_version();
}

}  // namespace
}  // namespace quadlab::report
