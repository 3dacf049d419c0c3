// Writes a sample study report from synthetic data — every figure kind and every block kind of
// report/html_report.h — for the browser test (tests/report/browser_check.mjs), so that the
// report machinery is checked in a real browser before (and independently of) the studies.
//   quadlab_report_sample OUT_DIR    → OUT_DIR/sample/report.html (+ figures/), OUT_DIR/index.html
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <numbers>

#include "quadlab/report/html_report.h"
#include "quadlab/report/plots.h"

namespace {

using namespace quadlab;
using namespace quadlab::report;
namespace fs = std::filesystem;

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(a + (b - a) * k / (n - 1));
  return v;
}

// Unit-step response of ωn²/(s² + 2ζωn s + ωn²).
double second_order_step(double t, double wn, double z) {
  const double wd = wn * std::sqrt(1.0 - z * z);
  return 1.0 - std::exp(-z * wn * t) * (std::cos(wd * t) + z / std::sqrt(1.0 - z * z) * std::sin(wd * t));
}

void build(const fs::path& out) {
  const fs::path dir = out / "sample";
  const fs::path figs = dir / "figures";
  HtmlReport r("Sample study (synthetic data)", "Checks the report machinery: every figure and block kind");

  r.warning("The attitude model is not stabilizable: its controllability matrix has rank 9 of 11 (synthetic warning text).");
  r.warning("A very long warning without spaces to check wrapping: " + std::string(180, 'x'));

  r.heading("Identification");
  r.paragraph("Thrust against PWM with a least-squares line and residuals (synthetic points).\n\n"
              "A second paragraph with characters that must be escaped: <b>not bold</b> & \"quotes\".");
  {
    std::vector<double> pwm, thrust, fit, resid;
    for (int k = 0; k <= 12; ++k) {
      const double p = 1200.0 + 25.0 * k;
      const double noise = 12.0 * std::sin(1.7 * k);
      pwm.push_back(p);
      thrust.push_back(4.0266 * p - 4791.07 + noise);
      fit.push_back(4.0266 * p - 4791.07);
      resid.push_back(noise);
    }
    Figure f;
    f.title = "Motor 4: thrust and least-squares line (synthetic)";
    Subplot a;
    a.xlabel = "PWM [µs]";
    a.ylabel = "thrust [mN]";
    a.series = {Series("measured", pwm, thrust, SeriesStyle::kPoints), Series("fit: 4.0266·PWM − 4791.07", pwm, fit)};
    Subplot b;
    b.xlabel = "PWM [µs]";
    b.ylabel = "residual [mN]";
    b.series = {Series("residual", pwm, resid, SeriesStyle::kLinePoints)};
    b.reference_lines.push_back({ReferenceLine::Axis::kY, 0.0, "#7f7f7f", SeriesStyle::kDashed});
    f.subplots = {a, b};
    f.columns = 2;
    f.height_px = 420;
    r.figure(render_figure(f, figs / "thrust_fit"), "Thrust against PWM, fit and residuals.");
  }
  r.results({"Identification", {{"thrust slope motor 4", "4.026559", "4.0266", Verdict::kReproduced, "thesis truncates"},
                                {"Jx [kg·m²]", "0.01368508", "0.0137", Verdict::kReproduced, ""},
                                {"measured model fit [%]", "58.2", "61.75", Verdict::kNotReproduced, "synthetic"},
                                {"intercept [mN]", "−4791.070", "", Verdict::kNoReference, ""}}});

  r.heading("Design");
  {
    const auto t = linspace(0.0, 0.6, 601);
    std::vector<double> y;
    for (double tk : t) y.push_back(second_order_step(tk, 16.140388, 0.8260851));
    // Markers from the sampled response itself (first crossings, last exit from ±2 %, maximum).
    StepMarkers m;
    std::size_t ipeak = 0;
    for (std::size_t k = 0; k < y.size(); ++k) {
      if (!m.rise_start_s && y[k] >= 0.1) m.rise_start_s = t[k];
      if (!m.rise_end_s && y[k] >= 0.9) m.rise_end_s = t[k];
      if (std::abs(y[k] - 1.0) > 0.02) m.settling_s = t[std::min(k + 1, y.size() - 1)];
      if (y[k] > y[ipeak]) ipeak = k;
    }
    m.peak_s = t[ipeak];
    m.peak_value = y[ipeak];
    r.figure(render_figure(step_response_figure("Closed-loop unit step", t, y, m, "θ / θref [-]"), figs / "step"));

    ComplexVector open(2), closed(2), z(1);
    open << Complex(0, 0), Complex(0, 0);
    closed << Complex(-13.333333, 9.095842), Complex(-13.333333, -9.095842);
    z << Complex(-1.0, 0.0);
    r.figure(render_figure(pole_zero_figure("Poles, open and closed loop", {{"open loop", open, {}, ""}, {"closed loop", closed, {}, ""}},
                                            PlaneKind::kContinuous),
                           figs / "pzmap_s"));
    ComplexVector zp(2);
    zp << Complex(0.871382, 0.080295), Complex(0.871382, -0.080295);
    r.figure(render_figure(pole_zero_figure("Discrete closed loop, Ts = 0.01 s", {{"Tustin", zp, z, ""}}, PlaneKind::kDiscrete),
                           figs / "pzmap_z"));
  }
  r.table({"Gains", {"row", "θ", "θ̇", "integral"}, {{"motor 4", "1.796473", "0.183891", "—"}, {"motor 2", "−2.084943", "−0.213420", "—"}}});
  {
    Table wide{"A wide table (scrolls inside its box, never widens the page)", {}, {}};
    std::vector<std::string> row;
    for (int c = 0; c < 24; ++c) {
      wide.header.push_back("column " + std::to_string(c + 1));
      row.push_back(std::to_string(0.001 * (c + 1) * 123456.789));
    }
    wide.rows.push_back(row);
    r.table(wide);
  }

  r.heading("Simulation");
  {
    const auto t = linspace(0.0, 20.0, 2001);
    std::vector<double> ref, theta, u4, u2;
    for (double tk : t) {
      const double rr = (tk >= 7.0 && tk < 15.0) ? 25.0 : 0.0;
      ref.push_back(rr);
      const double s = tk < 7.0 ? 0.0 : tk < 15.0 ? 25.0 * second_order_step(tk - 7.0, 4.0, 0.5)
                                                 : 25.0 * (1.0 - second_order_step(tk - 15.0, 4.0, 0.5));
      theta.push_back(s);
      u4.push_back(std::clamp(1300.0 + 3.0 * (rr - s), 1200.0, 1400.0));
      u2.push_back(std::clamp(1300.0 - 3.0 * (rr - s), 1200.0, 1400.0));
    }
    Figure f;
    f.title = "Rig response to the reference schedule (synthetic)";
    f.subplots.push_back(time_subplot(t, {{"θ", theta}, {"reference", ref, SeriesStyle::kDashed, "#000000"}}, "θ [deg]"));
    f.subplots.push_back(time_subplot(t, {{"PWM motor 4", u4, SeriesStyle::kStep}, {"PWM motor 2", u2, SeriesStyle::kStep}}, "PWM [µs]"));
    r.figure(render_figure(f, figs / "schedule"));

    Path3 ref3{"reference", {}, {}, {}}, act{"flown", {}, {}, {}};
    for (double tk : linspace(0.0, 120.0, 1201)) {
      const double a = 0.05 * tk;
      ref3.x.push_back(std::sin(a + std::numbers::pi / 2) - std::pow(std::sin(a + std::numbers::pi / 2), 3));
      ref3.y.push_back(std::sin(a) - std::pow(std::sin(a), 3));
      ref3.z.push_back(0.3 * tk);
      const double b = 0.05 * (tk - 0.35);
      act.x.push_back(std::sin(b + std::numbers::pi / 2) - std::pow(std::sin(b + std::numbers::pi / 2), 3));
      act.y.push_back(std::sin(b) - std::pow(std::sin(b), 3));
      act.z.push_back(0.3 * std::max(0.0, tk - 0.45));
    }
    r.figure(render_figure(trajectory_figure("Complex helix (eq. 4.3), synthetic", act, ref3), figs / "helix"));
    r.figure(render_figure(bar_comparison_figure("Controllers compared", {"rise [s]", "settling [s]", "overshoot [%/10]"},
                                                 {{"pole placement", {0.159, 0.246, 0.1}}, {"LQR", {0.21, 0.35, 0.0}},
                                                  {"LQI", {0.25, 0.41, 0.05}}, {"PID", {0.12, 0.9, 0.8}}},
                                                 "value"),
                           figs / "controllers"));
  }
  r.code("Closed-loop A − BK", "[   0.000000    1.000000]\n[-260.512130  -26.666670]");

  RunInfo info;
  info.date = utc_timestamp();
  info.seed = 12345;
  info.versions = default_versions();
  info.command = "quadlab_report_sample " + out.string();
  info.study_name = "sample-study.yaml";
  info.study_text = "# synthetic study file, echoed escaped\nname: sample <study> & co\nplant: {mass_kg: 0.352}\n"
                    "long_line: " + std::string(300, 'y') + "\n";
  r.run_info(info);
  r.write(dir / "report.html");
  write_index(out);
  std::printf("wrote %s and %s\n", (dir / "report.html").c_str(), (out / "index.html").c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    build(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadlab_report_sample: %s\n", e.what());
    return 1;
  }
  return 0;
}
