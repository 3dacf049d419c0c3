// The `uncertainty:` section of a hover-6dof study (montecarlo/uncertainty.h).
#include "quadlab/montecarlo/uncertainty.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "quadlab/core/error.h"

namespace quadlab::montecarlo {
namespace {

enum class Domain { kPositive, kNonnegative, kAny };

struct ParameterSpec {
  const char* key;
  HoverParameter which;
  bool per_rotor;
  Domain domain;
  const char* unit;  // for messages and results
};

constexpr ParameterSpec kSpecs[] = {
    {"mass_kg", HoverParameter::kMass, false, Domain::kPositive, "kg"},
    {"Ixx_kg_m2", HoverParameter::kIxx, false, Domain::kPositive, "kg·m²"},
    {"Iyy_kg_m2", HoverParameter::kIyy, false, Domain::kPositive, "kg·m²"},
    {"Izz_kg_m2", HoverParameter::kIzz, false, Domain::kPositive, "kg·m²"},
    {"Kf", HoverParameter::kKf, true, Domain::kPositive, "N/(rad/s)²"},
    {"Km", HoverParameter::kKm, true, Domain::kPositive, "N·m/(rad/s)²"},
    {"thrust_offset_N", HoverParameter::kThrustOffset, true, Domain::kAny, "N"},
    {"motor_time_constant_s", HoverParameter::kMotorTimeConstant, false, Domain::kNonnegative, "s"},
};

const ParameterSpec& spec_of(HoverParameter p) {
  for (const auto& s : kSpecs)
    if (s.which == p) return s;
  throw std::logic_error("unknown HoverParameter");
}

double nominal_value(HoverParameter p, const studies::Hover6dofStudy& s) {
  switch (p) {
    case HoverParameter::kMass: return s.vehicle.mass_kg;
    case HoverParameter::kIxx: return s.vehicle.Ixx_kg_m2;
    case HoverParameter::kIyy: return s.vehicle.Iyy_kg_m2;
    case HoverParameter::kIzz: return s.vehicle.Izz_kg_m2;
    case HoverParameter::kKf: return s.vehicle.thrust_coeff_N_s2;
    case HoverParameter::kKm: return s.vehicle.moment_coeff_N_m_s2;
    case HoverParameter::kThrustOffset: return 0.0;
    case HoverParameter::kMotorTimeConstant: return s.motor_lag.time_constant_s;
  }
  return 0.0;
}

std::string metric_scenario_name(sim::Trajectory t) {
  std::string n = sim::to_string(t);
  for (char& c : n)
    if (c == '-') c = '_';
  return "tracking_" + n;
}

Distribution load_distribution(const io::ConfigNode& n, const ParameterSpec& spec, double nominal) {
  if (!n.is_map()) n.fail(fmt::format("must be a mapping such as {{dist: normal, sigma_rel: 0.05}} (values in {})", spec.unit));
  Distribution d;
  d.kind = n.choice<DistributionKind>("dist", {{"normal", DistributionKind::kNormal}, {"uniform", DistributionKind::kUniform}});
  const auto relative_needs_nominal = [&](const char* key) {
    if (nominal == 0.0)
      n.at(key).fail(fmt::format("is relative to the nominal value, which is 0 for {}; give absolute bounds "
                                 "(sigma, or min and max, in {})", spec.key, spec.unit));
  };
  if (d.kind == DistributionKind::kNormal) {
    n.check_keys({"dist", "mean", "sigma", "sigma_rel", "truncate_sigmas"});
    d.mean = n.number("mean", nominal);
    const bool abs = n.has("sigma"), rel = n.has("sigma_rel");
    if (abs == rel) n.fail("a normal distribution needs exactly one of sigma (absolute, in the parameter's unit) or sigma_rel (fraction of the nominal value)");
    if (abs) {
      d.sigma = n.number("sigma");
      if (d.sigma < 0) n.at("sigma").fail(fmt::format("must be ≥ 0, got {}", d.sigma));
    } else {
      relative_needs_nominal("sigma_rel");
      const double r = n.number("sigma_rel");
      if (r < 0) n.at("sigma_rel").fail(fmt::format("must be ≥ 0, got {}", r));
      d.sigma = r * std::abs(nominal);
    }
    d.truncate_sigmas = n.positive_number("truncate_sigmas", 4.0);
    if (d.truncate_sigmas < 1.0) n.at("truncate_sigmas").fail("must be at least 1");
  } else {
    n.check_keys({"dist", "min", "max", "rel"});
    const bool bounds = n.has("min") || n.has("max"), rel = n.has("rel");
    if (bounds == rel) n.fail("a uniform distribution needs either min and max (in the parameter's unit) or rel (nominal · [1 − rel, 1 + rel])");
    if (rel) {
      relative_needs_nominal("rel");
      const double r = n.number("rel");
      if (r < 0 || r >= 1) n.at("rel").fail(fmt::format("must be in [0, 1), got {}", r));
      d.min = nominal - r * std::abs(nominal);
      d.max = nominal + r * std::abs(nominal);
    } else {
      d.min = n.number("min");
      d.max = n.number("max");
      if (d.max < d.min) n.at("max").fail(fmt::format("must be ≥ min ({}), got {}", d.min, d.max));
    }
  }
  if (spec.domain == Domain::kPositive && !(d.lower() > 0.0)) {
    n.fail(fmt::format("can give {} ≤ 0 {} (smallest sample {}); {} must stay positive — narrow the distribution",
                       spec.key, spec.unit, d.lower(), spec.key));
  }
  if (spec.domain == Domain::kNonnegative && !(d.lower() >= 0.0)) {
    n.fail(fmt::format("can give {} < 0 {} (smallest sample {}); {} must stay ≥ 0 — narrow the distribution",
                       spec.key, spec.unit, d.lower(), spec.key));
  }
  return d;
}

}  // namespace

double Distribution::lower() const {
  return kind == DistributionKind::kNormal ? mean - truncate_sigmas * sigma : min;
}
double Distribution::upper() const {
  return kind == DistributionKind::kNormal ? mean + truncate_sigmas * sigma : max;
}
double Distribution::sample(Rng& rng) const {
  if (kind == DistributionKind::kUniform) return rng.uniform(min, max);
  double z = 0.0;
  do {
    z = rng.normal();
  } while (std::abs(z) > truncate_sigmas);
  return mean + sigma * z;
}

std::vector<MetricInfo> hover_metrics(const CampaignScenarios& sc) {
  std::vector<MetricInfo> m;
  for (studies::Channel c : sc.steps) {
    const std::string s = std::string("step_") + studies::to_string(c);
    const bool angle = c == studies::Channel::kPhi || c == studies::Channel::kTheta || c == studies::Channel::kPsi;
    m.push_back({s, "overshoot_percent", "%"});
    m.push_back({s, "settling_time_s", "s"});
    m.push_back({s, "rise_time_s", "s"});
    m.push_back({s, "steady_state_offset", angle ? "rad" : "m"});
  }
  if (sc.tracking) {
    const std::string s = metric_scenario_name(*sc.tracking);
    m.push_back({s, "rms_error_m", "m"});
    m.push_back({s, "max_error_m", "m"});
  }
  return m;
}

HoverUncertainty load_hover_uncertainty(const io::ConfigNode& u, const studies::Hover6dofStudy& nominal) {
  if (!u.is_map()) u.fail("must be a mapping with parameters:, sensor_noise:, scenarios:, ... (docs/montecarlo.md)");
  u.check_keys({"parameters", "sensor_noise", "scenarios", "stability", "saturate_rotors", "worst_case_metric",
                "design"});
  HoverUncertainty h;
  h.design = u.choice("design", {{"redesign", HoverDesign::kRedesign}, {"thesis", HoverDesign::kThesis}},
                      HoverDesign::kRedesign);
  if (const auto ps = u.find("parameters")) {
    std::vector<std::string> known;
    for (const auto& s : kSpecs) known.emplace_back(s.key);
    ps->check_keys(known);
    for (const std::string& key : ps->keys()) {
      const ParameterSpec* spec = nullptr;
      for (const auto& s : kSpecs)
        if (key == s.key) spec = &s;
      UncertainParameter p;
      p.which = spec->which;
      p.key = key;
      p.per_rotor = spec->per_rotor;
      p.dist = load_distribution(ps->at(key), *spec, nominal_value(spec->which, nominal));
      h.parameters.push_back(p);
    }
  }
  if (const auto n = u.find("sensor_noise")) {
    n->check_keys({"position_m", "velocity_m_s", "angle_rad", "rate_rad_s"});
    h.noise.position_m = n->nonnegative_quantity("position_m", "m", 0.0);
    h.noise.angle_rad = n->nonnegative_quantity("angle_rad", "rad", 0.0);
    h.noise.rate_rad_s = n->nonnegative_quantity("rate_rad_s", "rad_s", 0.0);
    h.noise.velocity_m_s = n->number("velocity_m_s", 0.0);  // no velocity unit in io/config.h: m/s
    if (h.noise.velocity_m_s < 0) n->at("velocity_m_s").fail(fmt::format("must be ≥ 0 m/s, got {}", h.noise.velocity_m_s));
  }
  h.scenarios.steps = nominal.channels;
  h.scenarios.step_duration_s = nominal.step_duration_s;
  if (const auto sc = u.find("scenarios")) {
    sc->check_keys({"steps", "step_duration_s", "tracking", "tracking_duration_s"});
    if (const auto st = sc->find("steps")) {
      h.scenarios.steps.clear();
      for (const auto& e : st->elements()) {
        try {
          h.scenarios.steps.push_back(studies::parse_channel(e.as_string()));
        } catch (const InputError& err) {
          e.fail(err.what());
        }
      }
    }
    h.scenarios.step_duration_s = sc->positive_quantity("step_duration_s", "s", h.scenarios.step_duration_s);
    if (h.scenarios.step_duration_s < 0.05) sc->at("step_duration_s").fail("must be at least 0.05 s");
    if (const auto tr = sc->find("tracking")) {
      const std::string name = tr->as_string();
      if (name == "none") {
        h.scenarios.tracking.reset();
      } else {
        try {
          h.scenarios.tracking = sim::parse_trajectory(name);
        } catch (const InputError& err) {
          tr->fail(std::string(err.what()) + " (or none)");
        }
      }
    }
    h.scenarios.tracking_duration_s = sc->positive_quantity("tracking_duration_s", "s", h.scenarios.tracking_duration_s);
    if (h.scenarios.steps.empty() && !h.scenarios.tracking) sc->fail("has no scenario: list steps or name a tracking trajectory");
  }
  if (const auto st = u.find("stability")) {
    st->check_keys({"max_angle_deg", "max_final_error"});
    h.stability.max_angle_rad = st->positive_quantity("max_angle_deg", "rad", h.stability.max_angle_rad);
    if (h.stability.max_angle_rad > M_PI / 2) st->at("max_angle_deg").fail("must be at most 90 deg");
    h.stability.max_final_error = st->positive_number("max_final_error", h.stability.max_final_error);
  }
  h.saturate_rotors = u.boolean("saturate_rotors", true);
  const std::vector<MetricInfo> metrics = hover_metrics(h.scenarios);
  if (const auto w = u.find("worst_case_metric")) {
    h.worst_case_metric = w->as_string();
    std::vector<std::string> keys;
    for (const auto& m : metrics) keys.push_back(m.key());
    bool found = false;
    for (const auto& k : keys) found = found || k == h.worst_case_metric;
    if (!found) {
      const auto close = io::closest_match(h.worst_case_metric, keys);
      std::string list;
      for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
      w->fail(fmt::format("'{}' is not a metric of this campaign{} (metrics: {})", h.worst_case_metric,
                          close ? fmt::format("; did you mean '{}'?", *close) : "", list));
    }
  }
  if (h.parameters.empty() && !h.noise.any())
    u.fail("makes nothing uncertain: give parameters: with at least one distribution, or sensor_noise:");
  return h;
}

io::Json to_json(const HoverUncertainty& u) {
  io::Json params = io::Json::array();
  for (const auto& p : u.parameters) {
    const ParameterSpec& s = spec_of(p.which);
    io::Json d{{"parameter", p.key}, {"unit", s.unit}, {"per_rotor", p.per_rotor}};
    if (p.dist.kind == DistributionKind::kNormal) {
      d["dist"] = "normal";
      d["mean"] = p.dist.mean;
      d["sigma"] = p.dist.sigma;
      d["truncate_sigmas"] = p.dist.truncate_sigmas;
    } else {
      d["dist"] = "uniform";
      d["min"] = p.dist.min;
      d["max"] = p.dist.max;
    }
    params.push_back(d);
  }
  io::Json steps = io::Json::array();
  for (auto c : u.scenarios.steps) steps.push_back(studies::to_string(c));
  return io::Json{
      {"design", to_string(u.design)},
      {"parameters", params},
      {"sensor_noise",
       {{"position_m", u.noise.position_m}, {"velocity_m_s", u.noise.velocity_m_s},
        {"angle_rad", u.noise.angle_rad}, {"rate_rad_s", u.noise.rate_rad_s}}},
      {"scenarios",
       {{"steps", steps},
        {"step_duration_s", u.scenarios.step_duration_s},
        {"tracking", u.scenarios.tracking ? io::Json(sim::to_string(*u.scenarios.tracking)) : io::Json(nullptr)},
        {"tracking_duration_s", u.scenarios.tracking_duration_s}}},
      {"stability", {{"max_angle_rad", u.stability.max_angle_rad}, {"max_final_error", u.stability.max_final_error}}},
      {"saturate_rotors", u.saturate_rotors},
      {"worst_case_metric", u.worst_case_metric}};
}

std::vector<std::string> sampled_parameter_names(const HoverUncertainty& u) {
  std::vector<std::string> n;
  for (const auto& p : u.parameters) {
    if (p.per_rotor) {
      for (int i = 1; i <= 4; ++i) n.push_back(fmt::format("{}_{}", p.key, i));
    } else {
      n.push_back(p.key);
    }
  }
  return n;
}

std::vector<double> nominal_parameter_values(const HoverUncertainty& u, const studies::Hover6dofStudy& nominal) {
  std::vector<double> v;
  for (const auto& p : u.parameters) {
    const double x = nominal_value(p.which, nominal);
    for (int i = 0; i < (p.per_rotor ? 4 : 1); ++i) v.push_back(x);
  }
  return v;
}

const char* to_string(HoverDesign d) { return d == HoverDesign::kThesis ? "thesis" : "redesign"; }

HoverPlant nominal_plant(const studies::Hover6dofStudy& s) { return studies::nominal_hover_plant(s.vehicle, s.motor_lag); }

std::vector<double> sample_parameters(const HoverUncertainty& u, std::uint64_t seed, std::uint64_t run) {
  std::vector<double> v;
  for (std::size_t j = 0; j < u.parameters.size(); ++j) {
    Rng rng(stream_seed(seed, run, j));
    const auto& p = u.parameters[j];
    for (int i = 0; i < (p.per_rotor ? 4 : 1); ++i) v.push_back(p.dist.sample(rng));
  }
  return v;
}

HoverPlant perturbed_plant(const HoverUncertainty& u, const HoverPlant& nominal, const std::vector<double>& values) {
  HoverPlant p = nominal;
  std::size_t k = 0;
  for (const auto& par : u.parameters) {
    const std::size_t n = par.per_rotor ? 4 : 1;
    if (k + n > values.size()) throw std::invalid_argument("perturbed_plant: too few values");
    switch (par.which) {
      case HoverParameter::kMass: p.body.mass_kg = values[k]; break;
      case HoverParameter::kIxx: p.body.Ixx_kg_m2 = values[k]; break;
      case HoverParameter::kIyy: p.body.Iyy_kg_m2 = values[k]; break;
      case HoverParameter::kIzz: p.body.Izz_kg_m2 = values[k]; break;
      case HoverParameter::kKf: for (int i = 0; i < 4; ++i) p.Kf[i] = values[k + i]; break;
      case HoverParameter::kKm: for (int i = 0; i < 4; ++i) p.Km[i] = values[k + i]; break;
      case HoverParameter::kThrustOffset: for (int i = 0; i < 4; ++i) p.thrust_offset_N[i] = values[k + i]; break;
      case HoverParameter::kMotorTimeConstant: p.motor_lag.time_constant_s = values[k]; break;
    }
    k += n;
  }
  if (k != values.size()) throw std::invalid_argument("perturbed_plant: wrong number of values");
  return p;
}

}  // namespace quadlab::montecarlo
