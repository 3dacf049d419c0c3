// The hover-6dof study's figures and report.html (report module, docs/report.md).
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "report_support.h"
#include "quadlab/core/error.h"
#include "quadlab/report/figure.h"
#include "quadlab/report/html_report.h"
#include "quadlab/report/plots.h"
#include "quadlab/studies/hover_6dof.h"
#include "quadlab/studies/hover_6dof_guard_rails.h"

namespace quadlab::studies {
namespace {

namespace fs = std::filesystem;
using io::Json;
using report::Figure;
using report::RenderedFigure;
using report::Series;
using report::SeriesStyle;
using report::Subplot;

using detail::slurp;
using detail::TempDir;

std::string symbol(const std::string& channel) {
  if (channel == "phi") return "φ";
  if (channel == "theta") return "θ";
  if (channel == "psi") return "ψ";
  return channel;
}

std::string num(const Json& j, int decimals = 4) {
  if (j.is_number()) return fmt::format("{:.{}f}", j.get<double>(), decimals);
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  if (j.is_null()) return "—";
  return j.dump();
}

// The channels present in `j` (an object keyed by channel name), in the study's order φ θ ψ x y z.
std::vector<std::pair<std::string, const Json*>> by_channel(const Json& j) {
  std::vector<std::pair<std::string, const Json*>> o;
  for (Channel c : kAllChannels)
    if (j.contains(to_string(c))) o.emplace_back(to_string(c), &j[to_string(c)]);
  return o;
}

report::Verdict verdict(const Json& rep) {
  return rep.is_boolean() && rep.get<bool>() ? report::Verdict::kReproduced : report::Verdict::kNotReproduced;
}

// One subplot per channel: the linear response (solid) and the nonlinear plant (dashed), with the
// reference (dotted, black) given by `ref(t)`.
template <class Ref>
Figure response_figure(const std::string& title, const std::vector<HoverReportData::Response>& rs, Ref ref,
                       const std::string& what, bool step_markers) {
  Figure f;
  f.title = title;
  f.columns = rs.size() > 1 ? 2 : 1;
  f.width_px = rs.size() > 1 ? 1200 : 900;
  for (const auto& r : rs) {
    // x, y: the linear curve is the thesis's XY loop alone with ideal attitude (φ, θ equal their
    // references at once); the nonlinear one flies the redesigned cascade, the attitude loop
    // inside. They differ by controller and by the inner loop, not only by the plant.
    const bool xy = r.channel == "x" || r.channel == "y";
    const std::string lin_name = xy ? "thesis XY loop, ideal attitude (linear)" : "linear loop";
    const std::string nl_name = xy ? "redesigned cascade, attitude loop inside (nonlinear plant)" : "nonlinear plant";
    Subplot sp;
    if (step_markers && !r.t_s.empty()) {
      report::StepMarkers mk;
      const lti::StepInfo& si = r.linear_info;
      mk.initial_value = 0.0;
      mk.final_value = 1.0;
      if (si.peak_time_s && si.peak) {
        mk.peak_s = si.peak_time_s;
        mk.peak_value = si.peak;
      }
      mk.settling_s = si.settling_time_s;
      sp = report::step_subplot(r.t_s, r.linear, mk, lin_name, symbol(r.channel) + " / " + what + " [-]", "",
                                symbol(r.channel));
    } else {
      std::vector<double> rv;
      for (double t : r.t_s) rv.push_back(ref(t));
      sp = report::time_subplot(r.t_s, {{lin_name, r.linear}, {"reference", rv, SeriesStyle::kDotted, "#000000"}},
                                symbol(r.channel) + " / " + what + " [-]", symbol(r.channel));
    }
    if (!r.nonlinear.empty()) sp.series.emplace_back(nl_name, r.nl_t_s, r.nonlinear, SeriesStyle::kDashed, "#D95319");
    f.subplots.push_back(std::move(sp));
  }
  return f;
}

}  // namespace

void add_hover_6dof_report(const io::ConfigNode& root, const HoverReportData& d, StudyOutput& out) {
  add_hover_6dof_warnings(root, out);  // the guard rails (issue 9) into results.json first
  const Json& R = out.results;
  TempDir tmp("quadlab-hover-report");
  const fs::path fig_dir = tmp.path / "figures";
  std::vector<std::pair<RenderedFigure, std::string>> figs;
  std::vector<std::string> stems;
  const auto render = [&](const Figure& f, const std::string& stem, const std::string& caption) {
    figs.emplace_back(report::render_figure(f, fig_dir / stem), caption);
    stems.push_back(stem);
  };

  if (!d.steps.empty())
    render(response_figure("Unit-step responses (normalized by the step size)", d.steps, [](double) { return 1.0; },
                           "step", true),
           "step_responses",
           "Step responses per channel, divided by the step size: the linear single loop (Table 4.2 metrics; "
           "markers and overshoot from its step information) and the nonlinear plant (dashed). For x and y the "
           "two curves are different loops: the linear one is the thesis's XY loop alone with ideal attitude "
           "(φ, θ follow their references instantly), the nonlinear one the redesigned cascade with the attitude "
           "loop inside (the thesis's loops diverge in cascade).");

  {
    Figure f;
    f.title = "Closed-loop poles of the thesis loops (s-plane)";
    f.columns = 3;
    f.width_px = 1200;
    f.subplots.push_back(report::pole_zero_subplot({{"attitude", d.attitude_poles, {}, "#0072BD"}},
                                                   report::PlaneKind::kContinuous, "attitude (11 states)"));
    f.subplots.push_back(report::pole_zero_subplot({{"altitude", d.altitude_poles, {}, "#D95319"}},
                                                   report::PlaneKind::kContinuous, "altitude (3 states)"));
    f.subplots.push_back(report::pole_zero_subplot({{"xy", d.xy_poles, {}, "#EDB120"}},
                                                   report::PlaneKind::kContinuous, "xy (6 states)"));
    render(f, "pole_maps", "Closed-loop poles of the three LQR-with-integral loops designed by Bryson's rule.");
  }

  for (const auto& p : d.trajectories) {
    std::vector<double> alt, alt_ref;
    for (double z : p.z) alt.push_back(-z);
    for (double z : p.z_ref) alt_ref.push_back(-z);
    const Figure f = report::trajectory_figure("Trajectory " + p.name + " (nonlinear plant, designed cascade)",
                                               {"flown", p.x, p.y, alt}, {"reference", p.x_ref, p.y_ref, alt_ref});
    render(f, "trajectory_" + p.name, "Trajectory " + p.name + " flown on the nonlinear plant, with its reference "
                                          "(altitude = −z, NED).");
  }

  if (!d.ramps.empty())
    render(response_figure("Ramp responses (normalized by the slope)", d.ramps, [](double t) { return t; }, "slope",
                           false),
           "ramp_responses", "Ramp responses: linear loop, nonlinear plant (dashed), the ramp (dotted). x, y: the "
                             "linear curve is the thesis's XY loop with ideal attitude, the nonlinear one the "
                             "redesigned cascade with the attitude loop inside.");
  if (!d.sines.empty()) {
    const double w = d.sine_omega_rad_s;
    render(response_figure(fmt::format("Sine responses, ω = {:g} rad/s (normalized by the amplitude)", w), d.sines,
                           [w](double t) { return std::sin(w * t); }, "amplitude", false),
           "sine_responses", "Sine responses: linear loop, nonlinear plant (dashed), the reference (dotted). x, y: "
                             "the linear curve is the thesis's XY loop with ideal attitude, the nonlinear one the "
                             "redesigned cascade with the attitude loop inside.");
  }

  {
    Figure f;
    f.title = "Cascade: XY loop feeding the attitude references (18 states, linear)";
    f.columns = 2;
    f.width_px = 1200;
    f.subplots.push_back(report::pole_zero_subplot({{"thesis gains", d.cascade_thesis_poles, {}, "#A2142F"}},
                                                   report::PlaneKind::kContinuous, "thesis XY gains"));
    f.subplots.push_back(report::pole_zero_subplot({{"designed (time-scale separation)", d.cascade_designed_poles, {}, "#0072BD"}},
                                                   report::PlaneKind::kContinuous, "redesigned XY gains"));
    render(f, "cascade_poles", "Poles of the cascade with the thesis's XY gains and with the redesigned ones.");
  }

  if (!d.cascade_x_steps.empty()) {
    Figure f;
    f.title = "Cascade step comparison (normalized by the step size)";
    f.columns = 2;
    f.width_px = 1200;
    const auto subplot = [](const std::vector<HoverReportData::Comparison>& cs, const std::string& title,
                            const std::string& ylabel) {
      Subplot sp;
      sp.title = title;
      sp.xlabel = "t [s]";
      sp.ylabel = ylabel;
      const char* colors[] = {"#0072BD", "#A2142F", "#77AC30", "#D95319"};
      const SeriesStyle styles[] = {SeriesStyle::kLine, SeriesStyle::kLine, SeriesStyle::kLine, SeriesStyle::kDashed};
      double t_end = 0.0;
      for (std::size_t i = 0; i < cs.size(); ++i) {
        if (cs[i].t_s.empty()) continue;
        sp.series.emplace_back(cs[i].label, cs[i].t_s, cs[i].y, styles[i % 4], colors[i % 4]);
        t_end = std::max(t_end, cs[i].t_s.back());
      }
      sp.series.emplace_back("reference", std::vector<double>{0.0, t_end}, std::vector<double>{1.0, 1.0},
                             SeriesStyle::kDotted, "#000000");
      sp.yrange = report::Range{-0.5, 2.5};
      return sp;
    };
    f.subplots.push_back(subplot(d.cascade_x_steps, "x step: XY loop feeding the attitude references", "x / step [-]"));
    if (!d.altitude_steps.empty())
      f.subplots.push_back(subplot(d.altitude_steps, "z step: altitude loop", "z / step [-]"));
    render(f, "cascade_steps",
           "Cascade step comparison. Left: an x step through the thesis's XY loop with ideal (instantaneous) "
           "attitude, through the thesis's loops fed in cascade (unstable: the curve stops where it leaves the "
           "plot), and through the redesigned cascade on the linear and on the nonlinear plant. Right: a z step "
           "with the thesis's altitude loop (6.78 % overshoot) and the redesigned one.");
  }

  {
    Figure f;
    f.title = "Linearization validity: max |nonlinear − linear| of the normalized step";
    f.columns = 2;
    f.width_px = 1200;
    for (const char* ch : {"phi", "x"}) {
      std::vector<double> a, e;
      for (const auto& v : d.validity)
        if (v.channel == ch && std::isfinite(v.max_error)) {
          a.push_back(std::string(ch) == "phi" ? v.amplitude * 180.0 / M_PI : v.amplitude);
          e.push_back(v.max_error);
        }
      if (a.empty()) continue;
      Subplot sp;
      sp.title = std::string(ch) == "phi" ? "φ step" : "x step";
      sp.xlabel = std::string(ch) == "phi" ? "step size [deg]" : "step size [m]";
      sp.ylabel = "max error / step size [-]";
      Series s("max error", a, e, SeriesStyle::kLinePoints);
      s.marker = report::Marker::kCircle;
      sp.series.push_back(s);
      f.subplots.push_back(std::move(sp));
    }
    if (!f.subplots.empty())
      render(f, "validity", "Largest difference between the nonlinear and the linear closed-loop step, divided by "
                            "the step size, against the step size (diverged runs are omitted).");
  }

  // The report.
  report::HtmlReport r("6-DOF quadrotor hover: LQR loops, scenarios, cascade, trajectories",
                       "study " + root.source());
  for (const char* loop : {"attitude", "altitude", "xy"})
    if (R.contains("loops") && R["loops"].contains(loop))
      for (const auto& w : R["loops"][loop]["warnings"]) r.warning(std::string(loop) + " loop: " + w.get<std::string>());
  if (R.contains("cascade") && !R["cascade"]["stable"].get<bool>())
    r.warning("The thesis's loops in cascade are unstable: " + R["cascade"]["explanation"].get<std::string>() +
              ". x/y scenarios and trajectories use the redesigned XY loop.");

  if (R.contains("trajectories"))
    for (const auto& [name, j] : R["trajectories"].items())
      if (j.contains("diagnosis")) r.warning("Trajectory " + name + " " + j["diagnosis"].get<std::string>() + ".");
  if (R.contains("requirements_summary") && R["requirements_summary"].contains("redesigned") &&
      !R["requirements_summary"]["redesigned"]["met"].get<bool>())
    r.warning("The redesigned loops do not meet Table 3.1: see the requirements table.");

  add_warnings_section(r, R["warnings"], R["guard_rails_checked"]);
  r.heading("Step responses (Table 4.2)");
  {
    report::ResultTable t{"Step metrics of the linear loops against Table 4.2", {}};
    const char* keys[5] = {"DelayTime", "RiseTime0to100", "PeakTime", "Overshoot", "SettlingTime"};
    const char* names[5] = {"delay time [s]", "rise time 0–100 % [s]", "peak time [s]", "overshoot [%]",
                            "settling time 2 % [s]"};
    for (const auto& [ch, jp] : by_channel(R["step"])) {
      const Json& js = *jp;
      for (int k = 0; k < 5; ++k)
        t.rows.push_back({symbol(ch) + ": " + names[k], num(js[keys[k]]), num(js["thesis"][keys[k]], 2),
                          verdict(js["reproduced"][keys[k]]),
                          "reproduced if within one unit of the thesis's last printed digit"});
    }
    r.results(t);
  }
  for (std::size_t i = 0; i < figs.size(); ++i)
    if (stems[i] == "step_responses") r.figure(figs[i].first, figs[i].second);

  r.heading("Requirements (Table 3.1)");
  {
    for (const char* design : {"thesis", "redesigned"}) {
      report::Table t{std::string("Overshoot and rise time against Table 3.1: ") +
                          (std::string(design) == "thesis" ? "the thesis's loops" : "the redesigned loops"),
                      {"channel", "plant", "loop", "overshoot [%]", "max [%]", "rise time [s]", "max [s]", "met"},
                      {}};
      for (const auto& q : R["requirements"]) {
        if (q.value("design", std::string("thesis")) != design) continue;
        const bool ok = q["overshoot_ok"].get<bool>() && q["rise_ok"].get<bool>();
        t.rows.push_back({symbol(q["channel"].get<std::string>()), q["plant"].get<std::string>(),
                          q.value("loop", std::string()), q.contains("diverged") ? "diverged" : num(q["overshoot"], 2),
                          num(q["max_overshoot"], 1), num(q["rise_time"], 3), num(q["max_rise_time"], 1),
                          ok ? "✔ yes" : "✘ no"});
      }
      if (!t.rows.empty()) r.table(t);
    }
  }
  if (R.contains("redesign")) {
    const Json& rd = R["redesign"];
    r.heading("Redesign meeting Table 3.1", 3);
    r.paragraph(rd["explanation"].get<std::string>());
    const auto vec = [](const Json& v) {
      std::string o;
      for (const auto& x : v) o += (o.empty() ? "" : ", ") + fmt::format("{:.4g}", x.get<double>());
      return "[" + o + "]";
    };
    report::Table t{"Redesigned loops (Bryson maxima in the state order of each loop)",
                    {"loop", "Bryson maxima (states)", "overshoot [%]", "rise time 10–90 % [s]"},
                    {}};
    t.rows.push_back({"altitude (z vz dz)", vec(rd["altitude"]["max_states"]),
                      num(rd["altitude"]["step"]["Overshoot"], 3), num(rd["altitude"]["step"]["RiseTime"], 3)});
    if (rd["xy"]["step"].contains("x"))
      t.rows.push_back({"XY (x y vx vy dx dy), bandwidth ratio " + num(rd["xy"]["bandwidth_ratio"], 1),
                        vec(rd["xy"]["max_states"]), num(rd["xy"]["step"]["x"]["Overshoot"], 3),
                        num(rd["xy"]["step"]["x"]["RiseTime"], 3)});
    r.table(t);
    if (R.contains("cascade") && R["cascade"]["designed"].contains("ratio_sweep")) {
      report::Table sw{"Cascade x step against the bandwidth ratio (linear): the ratio alone does not bring the "
                       "overshoot under 5 %",
                       {"bandwidth ratio", "XY maxima", "stable", "overshoot [%]", "rise time [s]", "meets Table 3.1"},
                       {}};
      for (const auto& q : R["cascade"]["designed"]["ratio_sweep"])
        sw.rows.push_back({num(q["bandwidth_ratio"], 0), q["xy_maxima"].get<std::string>(), num(q["stable"]),
                           q.contains("overshoot") ? num(q["overshoot"], 3) : "—",
                           q.contains("rise_time") ? num(q["rise_time"], 3) : "—",
                           q.contains("meets_table_3_1") ? num(q["meets_table_3_1"]) : "no"});
      r.table(sw);
    }
  }

  r.heading("Closed-loop poles");
  for (std::size_t i = 0; i < figs.size(); ++i)
    if (stems[i] == "pole_maps") r.figure(figs[i].first, figs[i].second);

  r.heading("Ramp and sine responses (Tables 4.3, 4.4)");
  {
    report::ResultTable t{"Ramp lag and sine gain/phase of the linear loops", {}};
    for (const auto& [ch, jp] : by_channel(R["ramp"])) {
      const Json& js = *jp;
      t.rows.push_back({symbol(ch) + ": ramp lag at " + num(js["at_time"], 1) + " s", num(js["lag"]),
                        num(js["thesis"], 2), verdict(js["reproduced"]),
                        js["constant"].get<bool>() ? "lag constant" : "lag still changing: " + num(js["lag_rate"], 6) + " per s"});
    }
    for (const auto& [ch, jp] : by_channel(R["sine"])) {
      const Json& js = *jp;
      t.rows.push_back({symbol(ch) + ": sine amplitude ratio", num(js["amplitude_ratio"]),
                        num(js["thesis"]["amplitude_ratio"], 2), verdict(js["reproduced"]["amplitude_ratio"]),
                        "ω = " + num(js["omega"], 2) + " rad/s"});
      t.rows.push_back({symbol(ch) + ": sine phase lag [rad]", num(js["phase_lag"]), num(js["thesis"]["phase_lag"], 2),
                        verdict(js["reproduced"]["phase_lag"]), "least-squares fit over the last 5 periods"});
    }
    r.results(t);
  }
  for (std::size_t i = 0; i < figs.size(); ++i)
    if (stems[i] == "ramp_responses" || stems[i] == "sine_responses") r.figure(figs[i].first, figs[i].second);

  r.heading("Cascade");
  {
    const Json& c = R["cascade"];
    const Json& dz = c["designed"];
    r.paragraph(fmt::format("Thesis loops in cascade: {}. Redesign ({}): ρ = {}, inner bandwidth {} rad/s, outer "
                            "bandwidth {} rad/s, stable: {}.",
                            c["stable"].get<bool>() ? "stable" : "unstable", dz["method"].get<std::string>(),
                            num(dz["rho"], 6), num(dz["inner_bandwidth_rad_s"], 3), num(dz["outer_bandwidth_rad_s"], 3),
                            dz["stable"].get<bool>() ? "yes" : "no"));
  }
  for (std::size_t i = 0; i < figs.size(); ++i)
    if (stems[i] == "cascade_poles" || stems[i] == "cascade_steps") r.figure(figs[i].first, figs[i].second);

  r.heading("Trajectories (eqs. 4.1–4.3)");
  {
    report::Table t{"Tracking error on the nonlinear plant (designed cascade)",
                    {"trajectory", "duration [s]", "rms x [m]", "rms y [m]", "rms z [m]", "max x [m]", "max y [m]",
                     "max z [m]", "saturated", "followed"},
                    {}};
    for (const auto& [name, j] : R["trajectories"].items())
      t.rows.push_back({name, num(j["duration_s"], 1), num(j["rms_error"]["x"]), num(j["rms_error"]["y"]),
                        num(j["rms_error"]["z"]), num(j["max_error"]["x"]), num(j["max_error"]["y"]),
                        num(j["max_error"]["z"]), j["saturated"].get<bool>() ? "yes" : "no",
                        j.value("followed", false) ? "✔ yes" : "✘ no"});
    r.table(t);
  }
  for (std::size_t i = 0; i < figs.size(); ++i)
    if (stems[i].rfind("trajectory_", 0) == 0) r.figure(figs[i].first, figs[i].second);

  r.heading("Linearization validity");
  for (std::size_t i = 0; i < figs.size(); ++i)
    if (stems[i] == "validity") r.figure(figs[i].first, figs[i].second);

  report::RunInfo info;
  info.date = report::utc_timestamp();
  info.versions = report::default_versions();
  info.command = "quadlab run " + root.source();
  // The file name only: a long path is one unbreakable word that widens a narrow page (the
  // full path is in the command above).
  info.study_name = fs::path(root.source()).filename().string();
  info.study_text = slurp(root.source());
  r.run_info(info);  // no seed: the study is deterministic

  const std::string html = r.html(tmp.path);
  for (const auto& stem : stems)
    for (const char* ext : {".svg", ".png", ".csv"})
      out.files.emplace_back("figures/" + stem + ext, slurp(fig_dir / (stem + ext)));
  out.files.emplace_back("report.html", html);
}

}  // namespace quadlab::studies
