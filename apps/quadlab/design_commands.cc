// `quadlab design ...`: specs to poles, pole placement, LQR/DLQR, LQI and Bryson weights.
// Thin: read the inputs, call quadlab::design, convert the result struct to JSON.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>

#include "command.h"
#include "quadlab/core/error.h"
#include "quadlab/design/bryson.h"
#include "quadlab/design/lqi.h"
#include "quadlab/design/lqr.h"
#include "quadlab/design/pole_placement.h"
#include "quadlab/design/specs.h"

namespace quadlab::cli {
namespace {

struct DesignArgs {
  std::string in, poles, q, r, n, max_states, max_inputs;
  double settling = 0.0, overshoot = 0.0, band = 0.02, factor = 5.0, sample_time = 0.0;
  int order = 2;
};

DesignArgs& args() {
  static DesignArgs a;  // options outlive registration: CLI11 binds by reference
  return a;
}

std::string display(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// A weight matrix from its option (inline JSON or file) if given, else from field `field` of the
// input object; errors name the option or the file and field.
Matrix weight(const Json& obj, const std::string& path, const std::string& option,
              const std::string& field, bool required) {
  if (!option.empty()) {
    const std::string opt = "--" + std::string(1, static_cast<char>(std::tolower(field[0])));
    return io::matrix_from_json(io::parse_json_or_file(option, opt), opt);
  }
  if (!obj.contains(field)) {
    if (!required) return Matrix(0, 0);
    throw InputError(fmt::format("{}: missing field '{}' (give it in the file or with --{})",
                                 display(path), field,
                                 std::string(1, static_cast<char>(std::tolower(field[0])))));
  }
  try {
    return io::matrix_from_json(obj.at(field), field);
  } catch (const InputError& e) {
    throw with_context(e, display(path));
  }
}

lti::StateSpace system_of(const Json& obj, const std::string& path) {
  try {
    return io::state_space_from_json(obj);
  } catch (const InputError& e) {
    throw with_context(e, display(path));
  }
}

std::vector<std::string> state_names(const Json& obj) {
  std::vector<std::string> names;
  if (obj.contains("state_names") && obj.at("state_names").is_array()) {
    for (const auto& s : obj.at("state_names"))
      if (s.is_string()) names.push_back(s.get<std::string>());
  }
  return names;
}

Json complex_json(Complex z) { return Json::array({io::number_or_null(z.real()), io::number_or_null(z.imag())}); }

Json modes_json(const std::vector<design::UncontrollableMode>& modes,
                const std::vector<std::string>& names) {
  Json out = Json::array();
  for (const auto& m : modes) {
    Json dir = Json::array();
    const bool real = m.eigenvalue.imag() == 0.0;
    for (Eigen::Index i = 0; i < m.direction.size(); ++i) {
      dir.push_back(real ? io::number_or_null(m.direction(i).real()) : complex_json(m.direction(i)));
    }
    out.push_back(Json{{"eigenvalue", complex_json(m.eigenvalue)},
                       {"direction", dir},
                       {"description", design::describe_mode(m, names)}});
  }
  return out;
}

Json lqr_json(const design::LqrResult& r, const std::vector<std::string>& names) {
  return Json{{"K", io::matrix_to_json(r.K)},
              {"S", io::matrix_to_json(r.S)},
              {"poles", io::complex_to_json(r.poles)},
              {"residual", io::number_or_null(r.residual)},
              {"warnings", r.warnings},
              {"uncontrollable_modes", modes_json(r.uncontrollable_modes, names)},
              {"controllability_rank", r.n_controllable},
              {"S_on_controllable_subspace_only", r.cost_on_controllable_subspace_only}};
}

Json place_json(const design::PlaceResult& r) {
  return Json{{"K", io::matrix_to_json(r.K)},
              {"poles", io::complex_to_json(r.poles)},
              {"requested", io::complex_to_json(r.requested)},
              {"max_relative_error", io::number_or_null(r.max_relative_error)},
              {"rank_B", r.rank_B},
              {"warnings", r.warnings}};
}

Json run_regulator(bool discrete) {
  const auto& a = args();
  const Json obj = read_object(a.in);
  const lti::StateSpace sys = system_of(obj, a.in);
  if (discrete && !sys.is_discrete()) {
    throw InputError(fmt::format("{}: dlqr needs a discrete system: give Ts > 0 [s]", display(a.in)));
  }
  if (!discrete && sys.is_discrete()) {
    throw InputError(fmt::format("{}: the system has Ts = {} s; use 'design dlqr' for a discrete "
                                 "system", display(a.in), sys.Ts()));
  }
  const Matrix Q = weight(obj, a.in, a.q, "Q", true);
  const Matrix R = weight(obj, a.in, a.r, "R", true);
  const Matrix N = weight(obj, a.in, a.n, "N", false);
  // The weights' symmetry and definiteness are checked inside lqr/dlqr: name the file there too.
  const auto r = [&] {
    try {
      return discrete ? design::dlqr(sys.A(), sys.B(), Q, R, N) : design::lqr(sys.A(), sys.B(), Q, R, N);
    } catch (const InputError& e) {
      throw with_context(e, display(a.in));
    }
  }();
  return lqr_json(r, state_names(obj));
}

Json run_place(bool ackermann) {
  const auto& a = args();
  const Json obj = read_object(a.in);
  const lti::StateSpace sys = system_of(obj, a.in);
  const ComplexVector p =
      io::complex_vector_from_json(io::parse_json_or_file(a.poles, "--poles"), "--poles");
  const auto r = ackermann ? design::acker(sys.A(), sys.B(), p) : design::place(sys.A(), sys.B(), p);
  return place_json(r);
}

// Bryson maxima: numbers; null or "inf" for "no weight".
Vector maxima(const std::string& text, const std::string& opt) {
  const Json j = io::parse_json_or_file(text, opt);
  if (!j.is_array()) throw InputError(fmt::format("{} must be an array of maxima", opt));
  Vector v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    const Json& e = j[i];
    if (e.is_null() || (e.is_string() && (e == "inf" || e == "Inf"))) {
      v(static_cast<Eigen::Index>(i)) = std::numeric_limits<double>::infinity();
    } else if (e.is_number()) {
      v(static_cast<Eigen::Index>(i)) = e.get<double>();
    } else {
      throw InputError(fmt::format("{}[{}] must be a number (or null / \"inf\" for no weight) but is {}",
                                   opt, i, e.dump()));
    }
  }
  return v;
}

void register_design(CLI::App& app, GlobalOptions&) {
  auto& a = args();
  auto* design = app.add_subcommand("design", "Controller design: specs to poles, pole placement, LQR/DLQR, LQI, Bryson weights");
  design->require_subcommand(1);

  auto* specs = design->add_subcommand(
      "specs", "Desired poles from a settling time and an overshoot: ζ = −ln(Mp)/√(π²+ln²Mp), "
               "ωn = 4/(ζ·Ts) (2 % band) → {zeta, wn [rad/s], poles [rad/s], exact_settling_time [s]}");
  specs->add_option("--settling", a.settling, "Settling time Ts [s] (> 0)")->required();
  specs->add_option("--overshoot-pct", a.overshoot, "Percent overshoot Mp [%] in [0, 100)")->required();
  specs->add_option("--band", a.band, "Settling band, fraction of the final value (default 0.02 = 2 %)");
  specs->add_option("--order", a.order, "Number of poles (default 2); extra real poles at --factor × ζωn");
  specs->add_option("--factor", a.factor, "Extra real poles at this multiple of the dominant real part (default 5)");
  set_action(specs, [] {
    const auto& a = args();
    design::SpecsOptions o;
    o.band = a.band;
    o.order = a.order;
    o.extra_pole_factor = a.factor;
    const auto r = design::poles_from_specs(a.settling, a.overshoot, o);
    return Json{{"zeta", r.zeta},
                {"wn", r.wn_rad_s},
                {"sigma", r.sigma_1_s},
                {"poles", io::complex_to_json(r.poles)},
                {"exact_settling_time", r.exact_settling_time_s},
                {"peak_time", io::number_or_null(r.peak_time_s)}};
  });

  const char* place_in = "System JSON file {A, B} ('-' for stdin)";
  const char* poles_help =
      "Desired closed-loop poles [[re, im], ...] or numbers, inline JSON or a file "
      "(s-plane [rad/s] for a continuous system)";
  auto* place = design->add_subcommand(
      "place", "Pole placement: Hessenberg method (1 input), KNV robust assignment (several), "
               "minimum-norm allocation for redundant inputs (rank-deficient B) → {K, poles}");
  place->add_option("--in", a.in, place_in)->required();
  place->add_option("--poles", a.poles, poles_help)->required();
  set_action(place, [] { return run_place(false); });

  auto* acker = design->add_subcommand(
      "acker", "Ackermann's formula (single input only; inaccurate beyond a few states) → {K, poles}");
  acker->add_option("--in", a.in, place_in)->required();
  acker->add_option("--poles", a.poles, poles_help)->required();
  set_action(acker, [] { return run_place(true); });

  const char* q_help = "State weight Q (n×n, symmetric ⪰ 0) [1/unit²], inline JSON or file; overrides the file's Q";
  const char* r_help = "Input weight R (m×m, symmetric ≻ 0) [1/unit²], inline JSON or file; overrides the file's R";
  const char* n_help = "Cross weight N (n×m), inline JSON or file; overrides the file's N (default 0)";
  auto* lqr = design->add_subcommand(
      "lqr", "Continuous LQR, J = ∫ xᵀQx + uᵀRu + 2xᵀNu dt; exact gain for plants whose "
             "uncontrollable modes are marginal → {K, S, poles, residual, warnings, uncontrollable_modes}");
  lqr->add_option("--in", a.in, "JSON file {A, B, Q, R, N?, state_names?} ('-' for stdin)")->required();
  lqr->add_option("--q", a.q, q_help);
  lqr->add_option("--r", a.r, r_help);
  lqr->add_option("--n", a.n, n_help);
  set_action(lqr, [] { return run_regulator(false); });

  auto* dlqr = design->add_subcommand(
      "dlqr", "Discrete LQR, J = Σ xᵀQx + uᵀRu + 2xᵀNu, for a file with Ts > 0 [s] → as lqr");
  dlqr->add_option("--in", a.in, "JSON file {A, B, Ts, Q, R, N?} ('-' for stdin)")->required();
  dlqr->add_option("--q", a.q, q_help);
  dlqr->add_option("--r", a.r, r_help);
  dlqr->add_option("--n", a.n, n_help);
  set_action(dlqr, [] { return run_regulator(true); });

  auto* lqi = design->add_subcommand(
      "lqi", "LQR with integral action d = ∫(r − y): Ã = [A 0; −C 0], B̃ = [B; 0], u = −Kx·x − Ki·d "
             "→ {K, Kx, Ki, S, poles, residual, warnings, uncontrollable_modes}");
  lqi->add_option("--in", a.in,
                  "JSON file {A, B, C, Q ((n+p)×(n+p): states then integrators), R, Ts?} "
                  "('-' for stdin); Ts > 0: discrete plant, accumulator d += Ts·(r − y)")
      ->required();
  lqi->add_option("--q", a.q, q_help);
  lqi->add_option("--r", a.r, r_help);
  lqi->add_option("--sample-time", a.sample_time,
                  "Design the exact sampled-data (ZOH) LQI of the continuous plant for this sample "
                  "time [s] (cost discretized exactly)");
  set_action(lqi, [] {
    const auto& a = args();
    const Json obj = read_object(a.in);
    const lti::StateSpace sys = system_of(obj, a.in);
    const Matrix Q = weight(obj, a.in, a.q, "Q", true);
    const Matrix R = weight(obj, a.in, a.r, "R", true);
    const auto r = a.sample_time > 0.0 ? design::lqi_sampled(sys, a.sample_time, Q, R)
                                       : design::lqi(sys, Q, R);
    Json j = lqr_json(r.lqr, {});
    j["Kx"] = io::matrix_to_json(r.Kx);
    j["Ki"] = io::matrix_to_json(r.Ki);
    j["augmented"] = io::system_to_json(r.augmented);
    return j;
  });

  auto* bryson = design->add_subcommand(
      "bryson", "Bryson's rule Q = diag(1/x_max²), R = diag(1/u_max²) → {Q, R}");
  bryson->add_option("--max-states", a.max_states,
                     "Largest acceptable deviation of each state, in its unit (m, m/s, rad, ...); "
                     "null or \"inf\" for no weight")
      ->required();
  bryson->add_option("--max-inputs", a.max_inputs,
                     "Largest acceptable deviation of each input, in its unit (N, N·m, rad, ...)")
      ->required();
  set_action(bryson, [] {
    const auto& a = args();
    const auto w = design::bryson(maxima(a.max_states, "--max-states"),
                                  maxima(a.max_inputs, "--max-inputs"));
    return Json{{"Q", io::matrix_to_json(w.Q)}, {"R", io::matrix_to_json(w.R)}};
  });
}

}  // namespace

QUADLAB_REGISTER_COMMANDS(20, register_design);

}  // namespace quadlab::cli
