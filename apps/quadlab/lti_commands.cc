// `quadlab lti ...`: analysis, discretization and time responses of state-space systems.
#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "command.h"
#include "quadlab/core/error.h"
#include "quadlab/io/table.h"
#include "quadlab/lti/analysis.h"
#include "quadlab/lti/c2d.h"
#include "quadlab/lti/fit.h"
#include "quadlab/lti/response.h"
#include "quadlab/lti/step_info.h"

namespace quadlab::cli {
namespace {

Json rank_json(const Matrix& M, const Eigen::Index n) {
  const auto r = lti::numerical_rank(M);
  return Json{{"rank", r.rank},
              {"n", n},
              {"tolerance", r.tolerance},
              {"singular_values", io::vector_to_json(r.singular_values)},
              {"matrix", io::matrix_to_json(M)}};
}

// Options of every lti subcommand (only one runs per process; CLI11 binds by reference, so they
// must outlive registration).
struct LtiOptions {
  std::string in;
  std::string method = "zoh";
  double ts = 0.0;
  double prewarp = 0.0;
  int input = 1;
  std::string output = "1";
  double t_final = 0.0;
  double dt = 0.0;
  bool states = false;
  std::string data;
  std::string time_col;
  std::string input_cols;
  std::string hold = "zoh";
  std::string x0;
  int model_output = 1;
  double settling_band = 0.02;
  std::string rise_limits = "0.1,0.9";
  double step_time = std::nan("");
  std::string y_initial, y_final;
  double initial_window = 0.0;
  double final_window = 0.1;
};
LtiOptions& opt() {
  static LtiOptions o;
  return o;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    if (b == std::string::npos) throw InputError(fmt::format("empty entry in the list '{}'", s));
    out.push_back(item.substr(b, e - b + 1));
  }
  if (out.empty()) throw InputError("an empty column list");
  return out;
}

double parse_number(const std::string& s, const std::string& what) {
  try {
    std::size_t pos = 0;
    const double v = std::stod(s, &pos);
    if (pos != s.size() || !std::isfinite(v)) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw InputError(fmt::format("{}: '{}' is not a finite number", what, s));
  }
}

int parse_index(const std::string& s, const std::string& what) {
  const double v = parse_number(s, what);
  if (v < 1 || v != std::floor(v) || v > 1e9) {
    throw InputError(fmt::format("{}: '{}' must be a positive integer (1-based)", what, s));
  }
  return static_cast<int>(v);
}

Json response_json(const lti::TimeResponse& r, bool with_states) {
  Json j{{"t", io::vector_to_json(r.t)}, {"y", io::matrix_to_json(r.y)}};
  if (with_states) j["x"] = io::matrix_to_json(r.x);
  return j;
}

lti::TimeGridOptions grid() { return {.t_final_s = opt().t_final, .dt_s = opt().dt}; }

Json step_info_json(const lti::StepInfo& s) {
  auto num = [](const std::optional<double>& v) { return v ? io::number_or_null(*v) : Json(nullptr); };
  return Json{{"RiseTime", num(s.rise_time_s)},
              {"SettlingTime", num(s.settling_time_s)},
              {"SettlingMin", num(s.settling_min)},
              {"SettlingMax", num(s.settling_max)},
              {"Overshoot", num(s.overshoot_percent)},
              {"Undershoot", num(s.undershoot_percent)},
              {"Peak", num(s.peak)},
              {"PeakTime", num(s.peak_time_s)},
              {"DelayTime", num(s.delay_time_s)},
              {"RiseTime0to100", num(s.rise_time_0to100_s)},
              {"y_initial", io::number_or_null(s.y_initial)},
              {"y_final", io::number_or_null(s.y_final)},
              {"notes", s.notes}};
}

lti::StepInfoOptions metric_options() {
  const auto lim = split_list(opt().rise_limits);
  if (lim.size() != 2) {
    throw InputError(fmt::format("--rise-limits: expected two fractions 'low,high', got '{}'",
                                 opt().rise_limits));
  }
  lti::StepInfoOptions o;
  o.settling_band = opt().settling_band;
  o.rise_low = parse_number(lim[0], "--rise-limits");
  o.rise_high = parse_number(lim[1], "--rise-limits");
  return o;
}

// Input samples (nu × N) from table columns.
Matrix input_matrix(const io::Table& table, const std::vector<std::string>& cols) {
  Matrix u(static_cast<Eigen::Index>(cols.size()), table.rows());
  for (std::size_t i = 0; i < cols.size(); ++i) {
    u.row(static_cast<Eigen::Index>(i)) = table.column(cols[i]).transpose();
  }
  return u;
}

Vector time_column(const io::Table& table) {
  if (opt().time_col.empty()) throw InputError("--time is required with --data");
  const auto idx = table.column_index(opt().time_col);
  io::require_increasing_time(table, idx);
  return table.data.col(idx);
}

// A logged experiment for lsim/compare: the table of --data, its --time column (checked to be
// increasing) and the --input columns as an nu × N matrix, one column per system input.
struct LoggedInputs {
  io::Table table;
  Vector t;
  Matrix u;
};

LoggedInputs read_logged_inputs(const lti::StateSpace& sys) {
  LoggedInputs log{io::read_table(opt().data), {}, {}};
  log.t = time_column(log.table);
  const auto cols = split_list(opt().input_cols);
  if (static_cast<Eigen::Index>(cols.size()) != sys.nu()) {
    throw InputError(fmt::format("--input names {} column(s) but the system has {} input(s)",
                                 cols.size(), sys.nu()));
  }
  log.u = input_matrix(log.table, cols);
  return log;
}

void add_in(CLI::App* cmd, bool required = true) {
  auto* o = cmd->add_option("--in", opt().in, "System JSON file {A, B, C, D, Ts} ('-' for stdin)");
  if (required) o->required();
}

void add_grid(CLI::App* cmd) {
  cmd->add_option("--t-final", opt().t_final,
                  "Final time [s] (default: automatic, ~8 time constants of the slowest mode)");
  cmd->add_option("--dt", opt().dt,
                  "Time step [s] (default: automatic; discrete systems use their Ts)");
  cmd->add_flag("--states", opt().states, "Also return the states x (nx rows)");
}

void register_lti(CLI::App& app, GlobalOptions&) {
  auto* lti = app.add_subcommand("lti", "Linear time-invariant systems: analysis, c2d, responses");
  lti->require_subcommand(1);
  auto& o = opt();

  auto* poles = lti->add_subcommand("poles", "Poles of a system (eigenvalues of A) as [re, im]");
  add_in(poles);
  set_action(poles, [] {
    const auto sys = read_system(opt().in);
    return Json{{"poles", io::complex_to_json(lti::poles(sys))}};
  });

  auto* dcgain = lti->add_subcommand("dcgain", "Steady-state gain (Inf where an integrator is excited)");
  add_in(dcgain);
  set_action(dcgain, [] {
    const auto sys = read_system(opt().in);
    return Json{{"dcgain", io::matrix_to_json(lti::dc_gain(sys))}};
  });

  auto* ctrb = lti->add_subcommand(
      "ctrb", "Controllability matrix [B AB ... A^(n-1)B] and its numerical rank (SVD, tol = max(size)·σmax·eps)");
  add_in(ctrb);
  set_action(ctrb, [] {
    const auto sys = read_system(opt().in);
    return rank_json(lti::ctrb(sys.A(), sys.B()), sys.nx());
  });

  auto* obsv = lti->add_subcommand(
      "obsv", "Observability matrix [C; CA; ...; CA^(n-1)] and its numerical rank");
  add_in(obsv);
  set_action(obsv, [] {
    const auto sys = read_system(opt().in);
    return rank_json(lti::obsv(sys.A(), sys.C()), sys.nx());
  });

  auto* c2d = lti->add_subcommand(
      "c2d",
      "Discretize a continuous system: zoh (block matrix exponential), tustin (scipy/thesis "
      "realisation; MATLAB/Octave return another realisation of the same transfer function) or foh");
  add_in(c2d);
  c2d->add_option("--method", o.method, "zoh | tustin | foh (default zoh)");
  c2d->add_option("--ts", o.ts, "Sample time [s] (> 0)")->required();
  c2d->add_option("--prewarp", o.prewarp,
                  "Tustin prewarp frequency [rad/s] (0 < W < π/Ts; default 0: none)");
  set_action(c2d, [] {
    const auto sys = read_system(opt().in);
    const auto method = lti::parse_discretization(opt().method);
    try {
      return io::system_to_json(
          lti::c2d(sys, opt().ts, method, {.prewarp_rad_s = opt().prewarp}));
    } catch (const InputError& e) {
      throw with_context(e, opt().in == "-" ? "<stdin>" : opt().in);
    }
  });

  auto* step = lti->add_subcommand("step", "Unit-step response from rest: {t [s], y [outputs × samples]}");
  add_in(step);
  step->add_option("--input", o.input, "Input that steps (1-based, default 1)");
  add_grid(step);
  set_action(step, [] {
    const auto sys = read_system(opt().in);
    return response_json(lti::step(sys, opt().input - 1, grid()), opt().states);
  });

  auto* impulse = lti->add_subcommand(
      "impulse", "Impulse response (continuous: C e^{At} B, Dirac of D omitted; discrete: u[0] = 1)");
  add_in(impulse);
  impulse->add_option("--input", o.input, "Input that receives the impulse (1-based, default 1)");
  add_grid(impulse);
  set_action(impulse, [] {
    const auto sys = read_system(opt().in);
    return response_json(lti::impulse(sys, opt().input - 1, grid()), opt().states);
  });

  auto* initial = lti->add_subcommand("initial", "Free response from an initial state x0 (zero input)");
  add_in(initial);
  initial->add_option("--x0", o.x0, "Initial state as a JSON array, e.g. [1, 0] (state units)")
      ->required();
  add_grid(initial);
  set_action(initial, [] {
    const auto sys = read_system(opt().in);
    const Vector x0 = io::vector_from_json(io::parse_json_or_file(opt().x0, "--x0"), "--x0");
    return response_json(lti::initial(sys, x0, grid()), opt().states);
  });

  auto* lsim = lti->add_subcommand(
      "lsim", "Response to logged inputs from a CSV/TSV file, on its time base, from rest or --x0");
  add_in(lsim);
  lsim->add_option("--data", o.data, "CSV/TSV file with the time and input columns")->required();
  lsim->add_option("--time", o.time_col, "Time column [s]: header name or 1-based number")->required();
  lsim->add_option("--input", o.input_cols,
                   "Input column(s), comma-separated, one per system input (input units)")
      ->required();
  lsim->add_option("--hold", o.hold, "Input between samples: zoh | foh (default zoh)");
  lsim->add_option("--x0", o.x0, "Initial state as a JSON array (default zeros)");
  lsim->add_flag("--states", o.states, "Also return the states x");
  set_action(lsim, [] {
    const auto sys = read_system(opt().in);
    const LoggedInputs log = read_logged_inputs(sys);
    lti::LsimOptions lo;
    if (opt().hold == "foh") {
      lo.hold = lti::InputHold::kFoh;
    } else if (opt().hold != "zoh") {
      throw InputError(fmt::format("--hold: unknown hold '{}' (use zoh or foh)", opt().hold));
    }
    if (!opt().x0.empty()) {
      lo.x0 = io::vector_from_json(io::parse_json_or_file(opt().x0, "--x0"), "--x0");
    }
    try {
      return response_json(lti::lsim(sys, log.u, log.t, lo), opt().states);
    } catch (const InputError& e) {
      throw with_context(e, log.table.source);
    }
  });

  auto* stepinfo = lti->add_subcommand(
      "stepinfo",
      "Step metrics (MATLAB stepinfo definitions + DelayTime, RiseTime0to100) of a system (--in) "
      "or of measured data (--data); Overshoot/Undershoot in %, times in s, null with notes where "
      "undefined");
  add_in(stepinfo, false);
  stepinfo->add_option("--input", o.input, "System input that steps (1-based, default 1)");
  stepinfo->add_option("--output", o.output,
                       "System output (1-based, default 1), or with --data the measured column");
  stepinfo->add_option("--settling-band", o.settling_band,
                       "Settling band half-width as a fraction of the step (default 0.02 = 2 %)");
  stepinfo->add_option("--rise-limits", o.rise_limits,
                       "Rise-time limits as fractions of the step, 'low,high' (default 0.1,0.9)");
  stepinfo->add_option("--data", o.data, "CSV/TSV file with a measured step response");
  stepinfo->add_option("--time", o.time_col, "With --data: time column [s] (name or 1-based number)");
  stepinfo->add_option("--step-time", o.step_time, "With --data: time of the step [s] (default: first sample)");
  stepinfo->add_option("--y-initial", o.y_initial,
                       "With --data: value before the step (default: estimated, see --initial-window)");
  stepinfo->add_option("--y-final", o.y_final,
                       "With --data: final value (default: mean over --final-window)");
  stepinfo->add_option("--initial-window", o.initial_window,
                       "With --data: y0 = mean over this many seconds before the step (default 0: "
                       "the sample at the step)");
  stepinfo->add_option("--final-window", o.final_window,
                       "With --data: yf = mean over this fraction of the record's end (default 0.1)");
  set_action(stepinfo, [] {
    const auto mo = metric_options();
    if (opt().data.empty() == opt().in.empty()) {
      throw InputError("stepinfo needs exactly one of --in (a system) or --data (measured samples)");
    }
    if (!opt().in.empty()) {
      const auto sys = read_system(opt().in);
      const int out = parse_index(opt().output, "--output");
      Json j = step_info_json(lti::step_info(sys, opt().input - 1, out - 1, mo));
      j["input"] = opt().input;
      j["output"] = out;
      return j;
    }
    const auto table = io::read_table(opt().data);
    const Vector t = time_column(table);
    const Vector y = table.column(opt().output);
    lti::DataStepInfoOptions d;
    d.metrics = mo;
    d.step_time_s = opt().step_time;
    if (!opt().y_initial.empty()) d.y_initial = parse_number(opt().y_initial, "--y-initial");
    if (!opt().y_final.empty()) d.y_final = parse_number(opt().y_final, "--y-final");
    d.initial_window_s = opt().initial_window;
    d.final_window_fraction = opt().final_window;
    try {
      Json j = step_info_json(lti::step_info(t, y, d));
      for (const auto& w : table.warnings) j["notes"].push_back(w);
      return j;
    } catch (const InputError& e) {
      throw with_context(e, table.source);
    }
  });

  auto* compare = lti->add_subcommand(
      "compare",
      "Simulate the system driven by logged inputs (ZOH, logged time base, from rest) and compare "
      "with a logged output: {fit_percent (NRMSE, MATLAB compare), mae, rmse}");
  add_in(compare);
  compare->add_option("--data", o.data, "CSV/TSV log")->required();
  compare->add_option("--time", o.time_col, "Time column [s] (name or 1-based number)")->required();
  compare->add_option("--input", o.input_cols, "Input column(s), comma-separated")->required();
  compare->add_option("--output", o.output, "Measured output column (name or 1-based number)")->required();
  compare->add_option("--model-output", o.model_output,
                      "System output compared with it (1-based, default 1)");
  set_action(compare, [] {
    const auto sys = read_system(opt().in);
    const LoggedInputs log = read_logged_inputs(sys);
    if (opt().model_output < 1 || opt().model_output > sys.ny()) {
      throw InputError(fmt::format("--model-output {} does not exist (the system has {} outputs)",
                                   opt().model_output, sys.ny()));
    }
    const Vector measured = log.table.column(opt().output);
    try {
      const auto r = lti::lsim(sys, log.u, log.t);
      const auto f = lti::fit_metrics(measured, r.y.row(opt().model_output - 1).transpose());
      Json j{{"fit_percent", f.fit_percent ? io::number_or_null(*f.fit_percent) : Json(nullptr)},
             {"mae", f.mae},
             {"rmse", f.rmse},
             {"samples", f.samples}};
      if (!f.note.empty()) j["notes"] = Json::array({f.note});
      return j;
    } catch (const InputError& e) {
      throw with_context(e, log.table.source);
    }
  });
}

}  // namespace

QUADLAB_REGISTER_COMMANDS(10, register_lti);

}  // namespace quadlab::cli
