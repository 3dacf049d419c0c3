// The rig-1dof study's figures (thesis 000, Figures 12–19 and more) and report.html, through the
// report module (docs/report.md). Figure stems and what each shows: docs/study-rig-1dof.md.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "report_support.h"
#include "quadlab/core/error.h"
#include "quadlab/report/figure.h"
#include "quadlab/report/html_report.h"
#include "quadlab/report/plots.h"
#include "quadlab/studies/rig_1dof.h"

namespace quadlab::studies {
namespace {

namespace fs = std::filesystem;
using io::Json;
using report::Figure;
using report::NamedSignal;
using report::RenderedFigure;
using report::Series;
using report::SeriesStyle;
using report::Subplot;

using detail::slurp;
using detail::TempDir;

std::string num(const Json& j, int decimals = 4) {
  if (j.is_number()) return fmt::format("{:.{}f}", j.get<double>(), decimals);
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  if (j.is_null()) return "—";
  if (j.is_string()) return j.get<std::string>();
  return j.dump();
}

std::string num(double v, int decimals = 4) { return fmt::format("{:.{}f}", v, decimals); }

// The thesis prints truncated or rounded digits: ours reproduces a printed value when they differ
// by less than one unit of its last printed digit.
report::Verdict digits_verdict(double ours, const std::string& thesis) {
  std::string t = thesis;
  std::replace(t.begin(), t.end(), ',', '.');
  const auto dot = t.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(t.size() - dot - 1);
  const double v = std::stod(t);
  return std::abs(ours - v) < std::pow(10.0, -decimals) * (1.0 + 1e-9) ? report::Verdict::kReproduced
                                                                       : report::Verdict::kNotReproduced;
}

report::ResultRow thesis_row(const std::string& quantity, double ours, int decimals, const std::string& thesis,
                             const std::string& note = "within one unit of the thesis's last printed digit") {
  return {quantity, num(ours, decimals), thesis, digits_verdict(ours, thesis), note};
}

report::ResultRow ours_row(const std::string& quantity, const std::string& ours, const std::string& note = {}) {
  return {quantity, ours, "—", report::Verdict::kNoReference, note};
}

const Json* find_by(const Json& arr, const std::string& key, const std::string& value) {
  for (const auto& e : arr)
    if (e.contains(key) && e[key] == value) return &e;
  return nullptr;
}

std::vector<double> scaled(const std::vector<double>& v, double k) {
  std::vector<double> o(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) o[i] = k * v[i];
  return o;
}

std::string pretty_name(const std::string& law) {
  static const std::map<std::string, std::string> names = {
      {"pole_placement_thesis", "pole placement (thesis K)"},
      {"pole_placement_physical", "pole placement (physical plant)"},
      {"lqr", "LQR"},
      {"lqi", "LQI"},
      {"lqi_tuned", "LQI (weights searched on the rig)"},
      {"integral_pole_placement", "integral pole placement"},
      {"pid_firmware", "PID (firmware)"}};
  const auto it = names.find(law);
  return it == names.end() ? law : it->second;
}

// Angle and motor signals of one rig run: top, reference (dashed black), true angle and what the
// firmware read (the complementary filter); bottom, the two PWM signals applied.
Figure rig_run_figure(const std::string& title, const sim::RigTrace& tr, double t_from = -1.0) {
  Eigen::Index a = 0;
  if (t_from > 0.0)
    while (a + 1 < tr.t_s.size() && tr.t_s(a) < t_from) ++a;
  const Eigen::Index n = tr.t_s.size() - a;
  auto seg = [&](const Vector& v) { return report::to_std(v.segment(a, n)); };
  Figure f;
  f.title = title;
  f.width_px = 1000;
  const auto t = seg(tr.t_s);
  f.subplots.push_back(report::time_subplot(
      t,
      {{"reference r", seg(tr.reference_deg), SeriesStyle::kStep, "#000000"},
       {"angle φ (true)", seg(tr.angle_deg), SeriesStyle::kLine, "#0072BD"},
       {"angle read by the firmware (filter)", seg(tr.measured_angle_deg), SeriesStyle::kDotted, "#D95319"}},
      "φ [deg]", "angle"));
  f.subplots.push_back(report::time_subplot(
      t, {{"PWM_4 (motor 4)", seg(tr.pwm4_us), SeriesStyle::kStep, "#77AC30"},
          {"PWM_2 (motor 2)", seg(tr.pwm2_us), SeriesStyle::kStep, "#7E2F8E"}},
      "signal [µs]", "motor commands (after saturation and truncation)"));
  return f;
}

}  // namespace

void add_rig_1dof_report(const Rig1DofStudy& s, const RigReportData& d, StudyOutput& out) {
  const Json& R = out.results;
  TempDir tmp("quadlab-rig-report");
  const fs::path fig_dir = tmp.path / "figures";
  std::vector<std::string> stems;
  std::map<std::string, std::pair<RenderedFigure, std::string>> figs;
  const auto render = [&](const Figure& f, const std::string& stem, const std::string& caption) {
    figs.emplace(stem, std::make_pair(report::render_figure(f, fig_dir / stem), caption));
    stems.push_back(stem);
  };
  constexpr double kmN = 1e3;  // the thesis's tables are in mN

  // ---- Figure 12: motor curves (thrust-stand points of both motors) ----
  if (d.motors.size() == 2) {
    Figure f;
    f.title = "Motor curves: thrust against PWM signal (Figure 12, Quadros 5 and 6)";
    Subplot sp;
    sp.xlabel = "PWM signal δ [µs]";
    sp.ylabel = "thrust [mN]";
    const char* colors[2] = {"#0072BD", "#D95319"};
    for (std::size_t i = 0; i < 2; ++i) {
      Series p(d.motors[i].name == "motor4" ? "motor 4" : "motor 2", d.motors[i].signal_us,
               scaled(d.motors[i].thrust_N, kmN), SeriesStyle::kLinePoints, colors[i]);
      p.marker = report::Marker::kCircle;
      sp.series.push_back(p);
    }
    f.subplots.push_back(sp);
    render(f, "fig12_motor_curves",
           "The thrust-stand data of both motors (thesis Quadros 5 and 6, in mN although the thesis labels "
           "them N). At the common base signal 1300 µs the two motors' thrusts differ.");
  }

  // ---- Figure 13: least-squares lines with residuals ----
  if (d.motors.size() == 2) {
    Figure f;
    f.title = "Least-squares thrust lines and their residuals (Figure 13)";
    f.columns = 2;
    f.width_px = 1200;
    for (const auto& m : d.motors) {
      const std::string label = m.name == "motor4" ? "motor 4" : "motor 2";
      Subplot sp;
      sp.title = label;
      sp.xlabel = "PWM signal δ [µs]";
      sp.ylabel = "thrust [mN]";
      Series pts("measured", m.signal_us, scaled(m.thrust_N, kmN), SeriesStyle::kPoints, "#000000");
      pts.marker = report::Marker::kCircle;
      sp.series.push_back(pts);
      const auto [lo, hi] = std::minmax_element(m.signal_us.begin(), m.signal_us.end());
      std::vector<double> xs, ys;
      for (int k = 0; k <= 20; ++k) {
        const double x = *lo + (*hi - *lo) * k / 20.0;
        xs.push_back(x);
        ys.push_back(kmN * (m.slope_N_per_us * x + m.intercept_N));
      }
      sp.series.emplace_back(fmt::format("LS line {:.6f} mN/µs · δ {:+.3f} mN (R² {:.6f})", kmN * m.slope_N_per_us,
                                         kmN * m.intercept_N, m.r2),
                             xs, ys, SeriesStyle::kLine, "#0072BD");
      f.subplots.push_back(sp);
    }
    for (const auto& m : d.motors) {
      Subplot sp;
      sp.title = (m.name == "motor4" ? "motor 4" : "motor 2") + std::string(": residuals");
      sp.xlabel = "PWM signal δ [µs]";
      sp.ylabel = "thrust − line [mN]";
      Series r("residual", m.signal_us, scaled(m.residual_N, kmN), SeriesStyle::kLinePoints, "#A2142F");
      r.marker = report::Marker::kCircle;
      sp.series.push_back(r);
      sp.reference_lines.push_back({report::ReferenceLine::Axis::kY, 0.0, "#7f7f7f", SeriesStyle::kDashed});
      f.subplots.push_back(sp);
    }
    render(f, "fig13_fit_lines",
           "Top: the measured points and the least-squares line of each motor (slope and intercept in the thesis's "
           "mN); bottom: the residuals (measured thrust − line) of each point.");
  }

  // ---- Figure 14: open-loop impulse and step ----
  if (!d.open_t_s.empty()) {
    Figure f;
    f.title = "Open-loop response of the model as published (Figure 14)";
    f.columns = 2;
    f.width_px = 1200;
    f.subplots.push_back(report::time_subplot(
        d.open_t_s, {{"input δ4 (motor 4)", d.open_impulse4}, {"input δ2 (motor 2)", d.open_impulse2}},
        "φ [deg] per µs·s", "impulse response"));
    f.subplots.push_back(report::time_subplot(d.open_t_s,
                                              {{"input δ4 (motor 4)", d.open_step4}, {"input δ2 (motor 2)", d.open_step2}},
                                              "φ [deg] per µs", "step response (1 µs)"));
    render(f, "fig14_open_loop",
           "The open loop is a double integrator (poles 0, 0): the impulse response grows linearly and the step "
           "response quadratically, with opposite signs for the two motors.");
  }

  // ---- pole–zero maps ----
  if (d.closed_loop_poles.size() > 0) {
    Figure f;
    f.title = "Poles: open loop, closed loop (s-plane) and the discretized closed loops (z-plane)";
    f.columns = 3;
    f.width_px = 1300;
    f.subplots.push_back(report::pole_zero_subplot({{"open loop (double integrator)", d.open_loop_poles, {}, "#000000"}},
                                                   report::PlaneKind::kContinuous, "open loop"));
    f.subplots.push_back(report::pole_zero_subplot(
        {{"design (as published)", d.closed_loop_poles, {}, "#0072BD"},
         {"thesis K on the physical plant", d.physical_closed_loop_poles, {}, "#D95319"}},
        report::PlaneKind::kContinuous, "closed loop"));
    std::vector<report::PoleZeroSet> zs;
    for (const auto& dd : d.discrete)
      if (dd.method == "tustin") zs.push_back({fmt::format("Tustin Ts = {:g} s", dd.Ts), dd.poles, {}, ""});
    if (zs.empty())
      for (const auto& dd : d.discrete) zs.push_back({fmt::format("{} Ts = {:g} s", dd.method, dd.Ts), dd.poles, {}, ""});
    if (!zs.empty())
      f.subplots.push_back(report::pole_zero_subplot(zs, report::PlaneKind::kDiscrete, "discrete closed loop"));
    render(f, "pole_zero_maps",
           "Open-loop poles (0, 0); the designed closed-loop poles −13.33 ± 9.10j and, with the same gain on the "
           "physically consistent plant, poles 17.45 times closer in magnitude squared (slow, under-damped); the "
           "Tustin closed loops in the z-plane.");
  }

  // ---- Figure 15: closed-loop step and impulse ----
  if (!d.closed_t_s.empty()) {
    Figure f;
    f.title = "Closed-loop response of the type-1 servo (Figure 15)";
    f.columns = 2;
    f.width_px = 1200;
    report::StepMarkers mk;
    const lti::StepInfo& si = d.closed_step_info;
    mk.initial_value = si.y_initial;
    mk.final_value = si.y_final;
    mk.settling_s = si.settling_time_s;
    if (si.peak_time_s && si.peak) {
      mk.peak_s = si.peak_time_s;
      mk.peak_value = si.peak;
    }
    f.subplots.push_back(report::step_subplot(d.closed_t_s, d.closed_step, mk, "unit step", "φ / r [-]", "",
                                              "step response"));
    f.subplots.push_back(report::time_subplot(d.closed_t_s, {{"impulse response", d.closed_impulse}}, "φ [1/s]",
                                              "impulse response"));
    const auto metric = [](const std::optional<double>& v, int digits) {
      return v ? fmt::format("{:.{}f}", *v, digits) : std::string("—");
    };
    render(f, "fig15_closed_loop",
           "Unit-step response of the designed closed loop with its metrics (settling " +
               metric(si.settling_time_s, 3) + " s, overshoot " + metric(si.overshoot_percent, 2) +
               " %, peak at " + metric(si.peak_time_s, 3) + " s) and its impulse response.");
  }

  // ---- as published against physical ----
  if (!d.physical_step.empty()) {
    Figure f;
    f.title = "The thesis gain: model as published against the physically consistent plant";
    f.columns = 1;
    f.width_px = 1000;
    const Json& E = R["explaining_experiment"];
    std::vector<NamedSignal> sig = {
        {"as published (design): Mp " + num(R["design"]["stepinfo"]["overshoot_percent"], 2) + " %",
         d.closed_step, SeriesStyle::kLine, "#0072BD"},
        {"physical plant, linear: Mp " + num(E["thesis_gain_on_physical_plant_linear"]["stepinfo"]["overshoot_percent"], 1) +
             " %, peak at " + num(E["thesis_gain_on_physical_plant_linear"]["stepinfo"]["peak_time_s"], 3) + " s",
         d.physical_step, SeriesStyle::kLine, "#D95319"}};
    Subplot sp = report::time_subplot(d.closed_t_s, sig, "φ / r [-]", "linear closed loops, unit step");
    // The simulated rig with every effect, normalized by the step, on the same time axis.
    const sim::RigTrace& tr = d.thesis_gain_step;
    if (tr.t_s.size() > 0) {
      const double t0 = s.comparison_step_time_s, a = s.comparison_step_deg;
      std::vector<double> t, y;
      for (Eigen::Index i = 0; i < tr.t_s.size(); ++i)
        if (tr.t_s(i) >= t0 - 1e-9 && tr.t_s(i) - t0 <= d.closed_t_s.back() + 1e-9) {
          t.push_back(tr.t_s(i) - t0);
          y.push_back(tr.angle_deg(i) / a);
        }
      if (!t.empty())
        sp.series.emplace_back("simulated rig (all effects; starts at the offset): Mp " +
                                   num(E["thesis_gain_on_simulated_rig"]["stepinfo"]["overshoot_percent"], 1) + " %",
                               t, y, SeriesStyle::kDashed, "#77AC30");
    }
    sp.annotations.push_back({0.9, 0.25,
                              "measured (Quadro 7): Mp " + num(E["thesis_measured_quadro7"]["overshoot_percent"], 2) +
                                  " %, peak at " + num(E["thesis_measured_quadro7"]["peak_time_s"], 2) + " s",
                              false, 0.5, 0.5});
    f.subplots.push_back(sp);
    render(f, "published_vs_physical",
           "The gain designed on the model as published meets the specs on that model (blue), but on the physically "
           "consistent plant (input gain 17.45 times smaller) the same gain gives the large overshoot and the late "
           "peak the thesis measured (orange; simulated rig dashed, normalized by the step).");
  }

  // ---- Figure 16: discrete responses ----
  if (!d.discrete.empty()) {
    Figure f;
    f.title = fmt::format("Discretized closed loop, {:g}° step, against the continuous one (Figure 16)",
                          s.discretization_step_deg);
    std::vector<std::string> methods;
    for (const auto& dd : d.discrete)
      if (std::find(methods.begin(), methods.end(), dd.method) == methods.end()) methods.push_back(dd.method);
    f.columns = static_cast<int>(std::min<std::size_t>(2, methods.size()));
    f.width_px = methods.size() > 1 ? 1300 : 1000;
    for (const auto& m : methods) {
      Subplot sp;
      sp.title = m == "tustin" ? "Tustin" : (m == "zoh" ? "ZOH" : m);
      sp.xlabel = "t [s]";
      sp.ylabel = "φ [deg]";
      sp.series.emplace_back("continuous", d.continuous_t_s, d.continuous_deg, SeriesStyle::kLine, "#000000");
      for (const auto& dd : d.discrete) {
        if (dd.method != m) continue;
        sp.series.emplace_back(fmt::format("Ts = {:g} s: MAE {:.4g}°{}", dd.Ts, dd.mae,
                                           dd.percent_error ? fmt::format(" ({:.4g} %)", *dd.percent_error) : ""),
                               dd.t_s, dd.y_deg, SeriesStyle::kStep);
      }
      f.subplots.push_back(sp);
    }
    render(f, "fig16_discrete",
           "The closed loop discretized at each sample time, held between samples, against the continuous response; "
           "the legend gives the thesis's error metric (MAE against the continuous response, and MAE / mean |y|).");
  }

  // ---- Figures 17–19: the rig as it runs ----
  for (const auto& run : d.scenarios) {
    const Json* sj = find_by(R["simulations"], "name", run.name);
    bool has_dist = false;
    for (const auto& sc : s.scenarios)
      if (sc.name == run.name && !sc.disturbances.empty()) has_dist = true;
    if (run.description == "schedule") {
      Figure fr;
      fr.title = "Reference signal r of the firmware (Figure 18)";
      fr.width_px = 1000;
      fr.subplots.push_back(report::time_subplot(report::to_std(run.trace.t_s),
                                                 {{"r", report::to_std(run.trace.reference_deg), SeriesStyle::kStep,
                                                   "#000000"}},
                                                 "r [deg]", "sinal()"));
      render(fr, "fig18_reference_schedule", "The firmware's 60 s reference schedule (Appendix B, sinal()).");
      render(rig_run_figure("Simulated rig response to the reference r, thesis law (Figure 19)", run.trace),
             "fig19_schedule_response",
             "The rig simulated as it runs (sampled-data loop, every effect of the study file on) under the firmware's "
             "schedule with the generated thesis law: angle, what the firmware read, and the motor signals." +
                 (sj ? " Final value " + num((*sj)["final_value"], 2) + "°, peak command deviation " +
                           num((*sj)["peak_command"], 1) + " µs."
                     : std::string()));
    } else if (has_dist) {
      render(rig_run_figure("Simulated rig under manual disturbances (Figure 17): " + run.name, run.trace),
             "fig17_" + run.name,
             "Torque pulses at zero reference (the thesis pushed the bar by hand): the thesis law rejects them but the "
             "angle returns to the steady offset of the thrust imbalance, not to zero.");
    } else {
      render(rig_run_figure("Simulated rig: " + run.name + " (" + run.description + ")", run.trace), "sim_" + run.name,
             "The rig simulated as it runs, scenario " + run.name + ", thesis law." +
                 (sj ? " Final value " + num((*sj)["final_value"], 2) + "°." : std::string()));
    }
  }

  // ---- measured against model (Figure 19 with a log) ----
  if (!d.log_t_s.empty()) {
    const Json& V = R["validation"];
    Figure f;
    f.title = std::string(V["synthetic"].get<bool>() ? "SYNTHETIC log" : "Logged experiment") + " against the models";
    f.width_px = 1000;
    f.subplots.push_back(report::time_subplot(
        d.log_t_s,
        {{"reference r", d.log_reference_deg, SeriesStyle::kStep, "#000000"},
         {std::string(V["synthetic"].get<bool>() ? "log (synthetic)" : "measured"), d.log_angle_deg, SeriesStyle::kLine,
          "#7f7f7f"},
         {"thesis model (Tustin closed loop): fit " + num(V["fit_percent"], 2) + " %", d.log_model_thesis_deg,
          SeriesStyle::kLine, "#0072BD"},
         {"rig model (all effects): fit " + num(V["fit_percent_rig_model"], 2) + " %", d.log_model_rig_deg,
          SeriesStyle::kDashed, "#D95319"}},
        "φ [deg]"));
    render(f, "fig19_log_vs_model",
           std::string(V["synthetic"].get<bool>()
                           ? "The shipped log is SYNTHETIC (made by the simulator with noise and a plant mismatch; the "
                             "thesis's logs are not published). "
                           : "") +
               "The log against the thesis's linear model and the rig model driven by the logged reference, with the "
               "NRMSE fit as MATLAB's compare (thesis: " + num(V["thesis_fit_percent"], 2) + " %).");
  }

  // ---- controllers compared ----
  if (!d.comparison.empty()) {
    Figure f;
    f.title = fmt::format("Controllers on the same simulated rig, {:g}° step at t = {:g} s", s.comparison_step_deg,
                          s.comparison_step_time_s);
    f.columns = 2;
    f.width_px = 1300;
    const double t0 = s.comparison_step_time_s;
    auto window = [&](const sim::RigTrace& tr, const Vector& v) {
      Eigen::Index a = 0;
      while (a + 1 < tr.t_s.size() && tr.t_s(a) < t0 - 0.5) ++a;
      return std::make_pair(report::to_std(tr.t_s.tail(tr.t_s.size() - a)), report::to_std(v.tail(v.size() - a)));
    };
    Subplot rig, lin, cmd;
    rig.title = "rig, every effect on";
    lin.title = "ideal sampled loop (effects off)";
    cmd.title = "motor 4 signal on the rig";
    rig.xlabel = lin.xlabel = cmd.xlabel = "t [s]";
    rig.ylabel = lin.ylabel = "φ [deg]";
    cmd.ylabel = "PWM_4 [µs]";
    for (std::size_t i = 0; i < d.comparison.size(); ++i) {
      const std::string& color = report::color_cycle()[i % report::color_cycle().size()];
      const auto [t, y] = window(d.comparison[i].trace, d.comparison[i].trace.angle_deg);
      rig.series.emplace_back(pretty_name(d.comparison[i].name), t, y, SeriesStyle::kLine, color);
      const auto [tc, u] = window(d.comparison[i].trace, d.comparison[i].trace.pwm4_us);
      cmd.series.emplace_back(pretty_name(d.comparison[i].name), tc, u, SeriesStyle::kStep, color);
      if (i < d.comparison_linear.size()) {
        const auto [tl, yl] = window(d.comparison_linear[i].trace, d.comparison_linear[i].trace.angle_deg);
        lin.series.emplace_back(pretty_name(d.comparison[i].name), tl, yl, SeriesStyle::kLine, color);
      }
    }
    const auto [tr0, r0] = window(d.comparison[0].trace, d.comparison[0].trace.reference_deg);
    rig.series.emplace_back("reference", tr0, r0, SeriesStyle::kStep, "#000000");
    lin.series.emplace_back("reference", tr0, r0, SeriesStyle::kStep, "#000000");
    f.subplots = {rig, lin, cmd};
    render(f, "controllers_compared",
           "Pole placement (thesis and physical), LQR, LQI and the firmware's PID on the same rig: the angle with every "
           "effect on, the same laws on the ideal sampled loop, and motor 4's signal (saturation at " +
               num(s.min_signal_us, 0) + "–" + num(s.max_signal_us, 0) + " µs).");
  }

  // ================= the report =================
  report::HtmlReport r("1-DOF quadrotor rig: identification, design, discretization, simulation, validation",
                       "study " + s.source);
  r.warning("The thesis's thrust tables are labelled N but are mN (grams × 9.81): read as published, the model's input "
            "gain is 17.45 times larger than the physical one. Both variants are computed side by side.");
  if (R.contains("validation") && R["validation"]["synthetic"].get<bool>())
    r.warning("The validation log is SYNTHETIC (made by quadlab's rig simulator); the thesis's logs are not published.");
  for (const auto& l : R["embedded_laws"])
    if (l.contains("intended"))
      r.warning("The printed law '" + l["name"].get<std::string>() + "' has DC gain " + num(l["dc_gain"], 3) +
                ": a 25° reference settles at " + num(l["steady_angle_for_25deg"], 2) + "°.");
  if (R.contains("spec_check") && !R["spec_check"]["feasible"].get<bool>())
    r.warning(R["spec_check"]["explanation"].get<std::string>());

  if (R.contains("warnings")) add_warnings_section(r, R["warnings"], R.value("guard_rails_checked", Json::array()));

  // Identification
  r.heading("Identification (Figures 12–13)");
  {
    report::ResultTable t{"Least-squares thrust lines (thesis units mN and mN/µs)", {}};
    const Json& m = R["identification"]["motors"];
    const char* slopes[2] = {"4.0266", "4.6731"};
    for (std::size_t i = 0; i < m.size() && i < 2; ++i) {
      const std::string nm = m[i]["name"].get<std::string>();
      t.rows.push_back(thesis_row(nm + ": slope [mN/µs]", m[i]["slope_mN_per_us"].get<double>(), 6, slopes[i]));
      t.rows.push_back(ours_row(nm + ": intercept [mN]", num(m[i]["intercept_mN"], 3),
                                "standard error " + num(m[i]["intercept_se"].is_number()
                                                            ? Json(kmN * m[i]["intercept_se"].get<double>())
                                                            : Json(nullptr), 3) + " mN"));
      t.rows.push_back(ours_row(nm + ": R²", num(m[i]["r2"], 6), m[i]["method"].get<std::string>()));
      t.rows.push_back(ours_row(nm + ": thrust at the base signal [N]", num(m[i]["thrust_at_base_N"], 5)));
    }
    r.results(t);
  }
  for (const char* st : {"fig12_motor_curves", "fig13_fit_lines"})
    if (figs.count(st)) r.figure(figs.at(st).first, figs.at(st).second);

  // Model
  r.heading("Inertia and model (eq. 2.29, eq. 3.8, Figure 14)");
  {
    const Json& M = R["model"];
    report::ResultTable t{"Inertia and input matrix", {}};
    t.rows.push_back(thesis_row("Jx [kg·m²]", R["inertia"]["Jx"].get<double>(), 8, "0.0137"));
    t.rows.push_back(thesis_row("B(2,1) as published", M["as_published"]["B"][1][0].get<double>(), 5, "61.79"));
    t.rows.push_back(thesis_row("B(2,2) as published", M["as_published"]["B"][1][1].get<double>(), 5, "-71.71"));
    t.rows.push_back(ours_row("B(2,1) physical [rad/s² per µs]", num(M["physical"]["B"][1][0], 8), "SI throughout"));
    t.rows.push_back(ours_row("gain ratio as published / physical [deg]",
                              num(M["gain_ratio_as_published_over_physical_deg"], 4), "= 1000 · π/180 ≈ 17.45"));
    t.rows.push_back(ours_row("controllability rank / rank B", num(M["as_published"]["controllability_rank"], 0) + " / " +
                                                                   num(M["as_published"]["rank_B"], 0),
                              "rank-1 B: both motors act on one axis"));
    t.rows.push_back(ours_row("imbalance torque at the base signal [N·m]", num(M["imbalance_torque_at_base_N_m"], 6),
                              "the intercepts make the motors' thrusts differ"));
    r.results(t);
  }
  if (figs.count("fig14_open_loop")) r.figure(figs.at("fig14_open_loop").first, figs.at("fig14_open_loop").second);

  // Design
  r.heading("Design (pole placement, type-1 servo, Figure 15)");
  {
    const Json& D = R["design"];
    report::ResultTable t{"Specs, poles, gain and step metrics", {}};
    t.rows.push_back(thesis_row("ζ", D["zeta"].get<double>(), 7, "0.8261"));
    t.rows.push_back(thesis_row("ωn [rad/s]", D["wn"].get<double>(), 6, "16.1404"));
    t.rows.push_back(thesis_row("pole real part [1/s]", D["poles"][0][0].get<double>(), 6, "-13.3333"));
    t.rows.push_back(thesis_row("pole imaginary part [1/s]", std::abs(D["poles"][0][1].get<double>()), 6, "9.0958"));
    const char* kt[2][2] = {{"1.7965", "0.1839"}, {"-2.0849", "-0.2134"}};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        t.rows.push_back(thesis_row(fmt::format("K({},{})", i + 1, j + 1), D["K"][i][j].get<double>(), 6, kt[i][j]));
    t.rows.push_back(thesis_row("closed loop A(2,1)", D["closed_loop"]["A"][1][0].get<double>(), 5, "-260.5"));
    t.rows.push_back(thesis_row("closed loop A(2,2)", D["closed_loop"]["A"][1][1].get<double>(), 5, "-26.67"));
    const Json& si = D["stepinfo"];
    t.rows.push_back(thesis_row("settling time (2 %) [s]", si["settling_time_s"].get<double>(), 6, "0.2461"));
    t.rows.push_back(thesis_row("peak time [s]", si["peak_time_s"].get<double>(), 6, "0.3454"));
    t.rows.push_back(ours_row("overshoot [%]", num(si["overshoot_percent"], 4), "spec 1 %"));
    t.rows.push_back(ours_row("rise time 10–90 % [s]", num(si["rise_time_s"], 6)));
    r.results(t);
  }
  for (const char* st : {"fig15_closed_loop", "pole_zero_maps"})
    if (figs.count(st)) r.figure(figs.at(st).first, figs.at(st).second);

  // Discretization
  r.heading("Discretization (Figure 16)");
  {
    report::ResultTable t{"The thesis's error metric against the continuous step", {}};
    for (const auto& dj : R["discretization"]) {
      const std::string q = fmt::format("{} Ts = {:g} s", dj["method"].get<std::string>(), dj["Ts"].get<double>());
      t.rows.push_back(ours_row(q + ": MAE [deg]", num(dj["mae"], 7)));
      t.rows.push_back(ours_row(q + ": MAE / mean |y| [%]", num(dj["percent_error"], 6)));
    }
    r.results(t);
    report::Table at{"Discrete closed loops (A, B, C, D)", {"method", "Ts [s]", "A", "B", "C", "D"}, {}};
    at.numeric_right_aligned = false;
    for (const auto& dj : R["discretization"])
      at.rows.push_back({dj["method"].get<std::string>(), num(dj["Ts"], 3), dj["A"].dump(), dj["B"].dump(),
                         dj["C"].dump(), dj["D"].dump()});
    r.table(at);
  }
  if (figs.count("fig16_discrete")) r.figure(figs.at("fig16_discrete").first, figs.at("fig16_discrete").second);

  // Embedded laws
  r.heading("The embedded law");
  for (const auto& l : R["embedded_laws"]) {
    std::string text;
    for (const auto& line : l["firmware"]) text += line.get<std::string>() + "\n";
    r.code(l["name"].get<std::string>() + ": " + l["description"].get<std::string>() + " (DC gain " +
               num(l["dc_gain"], 4) + ")",
           text);
  }

  // Simulations
  r.heading("The rig as it runs (Figures 17–19)");
  {
    report::Table t{"Sampled-data simulations (thesis law, every effect of the study file)",
                    {"scenario", "reference", "final value [deg]", "peak command [µs]", "max angle [deg]",
                     "settling [s]", "overshoot [%]"},
                    {}};
    for (const auto& sj : R["simulations"]) {
      const bool step = sj["stepinfo"].is_object();
      t.rows.push_back({sj["name"].get<std::string>(), sj["reference"].get<std::string>(), num(sj["final_value"], 3),
                        num(sj["peak_command"], 1), num(sj["max_angle_deg"], 2),
                        step ? num(sj["stepinfo"]["settling_time_s"], 3) : "—",
                        step ? num(sj["stepinfo"]["overshoot_percent"], 2) : "—"});
    }
    r.table(t);
  }
  for (const auto& st : stems)
    if (st.rfind("fig17_", 0) == 0 || st == "fig18_reference_schedule" || st == "fig19_schedule_response" ||
        st.rfind("sim_", 0) == 0)
      r.figure(figs.at(st).first, figs.at(st).second);

  // Explaining the experiment
  r.heading("Explaining the experiment (Quadro 7)");
  {
    const Json& E = R["explaining_experiment"];
    const Json& lin = E["thesis_gain_on_physical_plant_linear"]["stepinfo"];
    const Json& rig = E["thesis_gain_on_simulated_rig"];
    const Json& q7 = E["thesis_measured_quadro7"];
    report::Table t{"The thesis gain: design, physical plant, simulated rig and the measurement",
                    {"quantity", "design (as published)", "physical plant (linear)", "simulated rig", "measured (Quadro 7)"},
                    {}};
    t.rows.push_back({"overshoot [%]", num(E["thesis_design"]["overshoot_percent"], 2), num(lin["overshoot_percent"], 2),
                      num(rig["stepinfo"]["overshoot_percent"], 2), num(q7["overshoot_percent"], 2)});
    t.rows.push_back({"peak time [s]", num(E["thesis_design"]["peak_time_s"], 4), num(lin["peak_time_s"], 4),
                      num(rig["stepinfo"]["peak_time_s"], 4), num(q7["peak_time_s"], 2)});
    t.rows.push_back({"settling [s] (rig and measured: 4 × 63.2 % time)", num(E["thesis_design"]["settling_time_s"], 4),
                      num(lin["settling_time_s"], 4), num(rig["settling_time_s_4tau"], 4),
                      num(q7["settling_time_s_4tau"], 2)});
    t.rows.push_back({"offset at zero reference [deg]", "0", "0", num(rig["offset_at_zero_reference_deg"], 2),
                      "≈ " + num(q7["offset_deg"], 0)});
    r.table(t);
    r.paragraph("Linear prediction of the offset (imbalance torque / stiffness): " +
                num(rig["offset_predicted_linear_deg"], 2) + "°.");
  }
  if (figs.count("published_vs_physical"))
    r.figure(figs.at("published_vs_physical").first, figs.at("published_vs_physical").second);

  // Controllers compared
  r.heading("Controllers compared on the same rig");
  {
    report::Table t{fmt::format("{:g}° step at t = {:g} s on the simulated rig (and on the ideal sampled loop)",
                                s.comparison_step_deg, s.comparison_step_time_s),
                    {"law", "settling [s]", "overshoot [%]", "offset [deg]", "offset at r = 0 [deg]",
                     "peak command [µs]", "ideal loop: settling [s]", "ideal loop: overshoot [%]",
                     "meets specs (ideal loop)"},
                    {}};
    for (const auto& c : R["comparison"])
      t.rows.push_back({pretty_name(c["name"].get<std::string>()), num(c["stepinfo"]["settling_time_s"], 3),
                        num(c["stepinfo"]["overshoot_percent"], 2), num(c["offset_deg"], 3),
                        num(c["offset_at_zero_reference_deg"], 3), num(c["peak_command"], 1),
                        num(c["stepinfo_linear"]["settling_time_s"], 3),
                        num(c["stepinfo_linear"]["overshoot_percent"], 2),
                        c["meets_specs_linear"].get<bool>() ? "✔ yes" : "✘ no"});
    r.table(t);
  }
  if (figs.count("controllers_compared"))
    r.figure(figs.at("controllers_compared").first, figs.at("controllers_compared").second);
  if (R.contains("spec_check")) {
    const Json& S = R["spec_check"];
    r.heading("Can the specs be met on the rig?", 3);
    r.paragraph(S["explanation"].get<std::string>());
    if (S.contains("rows")) {
      report::Table t{"Settling 0.3 s / overshoot 1 % on the simulated rig", {"check", "value", "limit", "met"}, {}};
      for (const auto& row : S["rows"])
        t.rows.push_back({row["check"].get<std::string>(), num(row["value"], 4), num(row["limit"], 4),
                          row["met"].get<bool>() ? "✔ yes" : "✘ no"});
      r.table(t);
    }
  }

  // Validation
  if (R.contains("validation")) {
    const Json& V = R["validation"];
    r.heading("Validation against the log (Figure 19)");
    report::ResultTable t{"Model fit (NRMSE, as MATLAB's compare)", {}};
    t.rows.push_back({"fit of the thesis model [%]", num(V["fit_percent"], 2), num(V["thesis_fit_percent"], 2),
                      V["synthetic"].get<bool>() ? report::Verdict::kNoReference : digits_verdict(V["fit_percent"].get<double>(), num(V["thesis_fit_percent"], 2)),
                      V["synthetic"].get<bool>() ? "SYNTHETIC log: not comparable with the thesis's experiment" : ""});
    t.rows.push_back(ours_row("fit of the rig model [%]", num(V["fit_percent_rig_model"], 2)));
    r.results(t);
    report::Table st{"Step metrics of the logged response, per step of the schedule",
                     {"step at [s]", "from [deg]", "to [deg]", "overshoot [%]", "peak time [s]", "settling [s]",
                      "4 × 63.2 % [s]"},
                     {}};
    for (const auto& sj : V["stepinfo_measured"]) {
      const Json& si = sj["stepinfo"];
      st.rows.push_back({num(sj["step_time_s"], 2), num(sj["from_deg"], 0), num(sj["to_deg"], 0),
                         num(si["overshoot_percent"], 2), num(si["peak_time_s"], 3), num(si["settling_time_s"], 3),
                         num(sj["settling_time_s_4tau"], 3)});
    }
    r.table(st);
    if (figs.count("fig19_log_vs_model"))
      r.figure(figs.at("fig19_log_vs_model").first, figs.at("fig19_log_vs_model").second);
  }

  report::RunInfo info;
  info.date = report::utc_timestamp();
  info.versions = report::default_versions();
  info.command = "quadlab run " + s.source;
  info.study_name = s.source;
  info.study_text = slurp(s.source);
  info.seed = s.imu.seed;
  r.run_info(info);

  const std::string html = r.html(tmp.path);
  for (const auto& stem : stems)
    for (const char* ext : {".svg", ".png", ".csv"}) out.files.emplace_back("figures/" + stem + ext, slurp(fig_dir / (stem + ext)));
  out.files.emplace_back("report.html", html);
}

}  // namespace quadlab::studies
