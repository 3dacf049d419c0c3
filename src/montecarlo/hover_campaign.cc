// Monte Carlo runs of the hover-6dof study (montecarlo/hover_campaign.h).
#include "quadlab/montecarlo/hover_campaign.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "quadlab/core/error.h"
#include "quadlab/io/json.h"
#include "quadlab/lti/step_info.h"

namespace quadlab::montecarlo {
namespace {

using namespace models;  // NOLINT: state index names
using studies::Channel;

bool is_angle(Channel c) { return c == Channel::kPhi || c == Channel::kTheta || c == Channel::kPsi; }
int state_of(Channel c) {
  static const int s[] = {kPhi, kTheta, kPsi, kX, kY, kZ};
  return s[static_cast<int>(c)];
}
double amplitude_of(const HoverCampaign& c, Channel ch) {
  return is_angle(ch) ? c.study.nonlinear_angle_amplitude_rad : c.study.nonlinear_position_amplitude_m;
}
studies::HoverReferences step_reference(Channel c, double v) {
  studies::HoverReferences r;
  switch (c) {
    case Channel::kPhi: r.phi = v; break;
    case Channel::kTheta: r.theta = v; break;
    case Channel::kPsi: r.psi = v; break;
    case Channel::kX: r.x = v; break;
    case Channel::kY: r.y = v; break;
    case Channel::kZ: r.z = v; break;
  }
  return r;
}

studies::HoverLoopConfig scenario_config(const HoverCampaign& c, const HoverPlant& plant, const HoverScenario& s,
                                         std::uint64_t noise_seed, bool with_noise) {
  const HoverUncertainty& u = c.uncertainty;
  studies::HoverLoopConfig cfg;
  cfg.params = c.study.vehicle;
  cfg.xy_loop = !s.channel || *s.channel == Channel::kX || *s.channel == Channel::kY;
  cfg.gains = cfg.xy_loop ? c.cascade_gains : c.single_loop_gains;
  cfg.plant = studies::PlantKind::kNonlinear;
  cfg.saturate = u.saturate_rotors;
  cfg.rotor_limits = c.study.rotor_limits;
  cfg.dt_s = c.study.dt_s;
  cfg.actual_plant = plant;
  // RK4 is unstable on Ω̇ = −Ω/τ for τ below about dt/2.8: such a lag is simulated as none.
  if (!(plant.motor_lag.time_constant_s >= 0.5 * c.study.dt_s)) cfg.actual_plant->motor_lag.time_constant_s = 0.0;
  if (with_noise) cfg.noise = u.noise;
  cfg.noise_seed = noise_seed;
  cfg.stop_tilt_rad = u.stability.max_angle_rad;
  return cfg;
}

HoverScenarioTrace simulate(const HoverCampaign& c, const HoverPlant& plant, const HoverScenario& s,
                            std::uint64_t noise_seed, long record_every, bool with_noise) {
  const HoverUncertainty& u = c.uncertainty;
  const double duration = s.channel ? u.scenarios.step_duration_s : u.scenarios.tracking_duration_s;
  const long steps = std::lround(duration / c.study.dt_s);
  std::function<studies::HoverReferences(double)> refs;
  if (s.channel) {
    const studies::HoverReferences r = step_reference(*s.channel, amplitude_of(c, *s.channel));
    refs = [r](double) { return r; };
  } else {
    refs = [&](double t) {
      const sim::PositionReference p = sim::trajectory_reference(*u.scenarios.tracking, t, c.study.trajectory_options);
      studies::HoverReferences r;
      r.x = p.position_m.x();
      r.y = p.position_m.y();
      r.z = p.position_m.z();
      return r;
    };
  }
  studies::HoverRun run =
      studies::simulate_hover_loop(scenario_config(c, plant, s, noise_seed, with_noise), refs, steps, record_every);
  HoverScenarioTrace tr;
  tr.t = std::move(run.t);
  tr.states = std::move(run.states);
  tr.finite = run.finite;
  tr.within_angle = !(run.stopped && run.finite);
  tr.max_tilt_rad = run.max_tilt_rad;
  return tr;
}

RunRecord run_with(const HoverCampaign& c, const HoverPlant& plant, std::uint64_t seed, long index, bool with_noise) {
  RunRecord r;
  r.index = index;
  const HoverUncertainty& u = c.uncertainty;
  std::uint64_t k = 0;
  for (Channel ch : u.scenarios.steps) {
    const HoverScenarioTrace tr = simulate(c, plant, HoverScenario{ch}, stream_seed(seed, static_cast<std::uint64_t>(index), 1000 + k),
                                           std::max(1L, std::lround(0.005 / c.study.dt_s)), with_noise);
    ++k;
    const double amp = amplitude_of(c, ch);
    const bool ok = tr.finite && tr.within_angle && tr.t.size() >= 2;
    if (!ok) {
      r.stable = false;
      for (int m = 0; m < 4; ++m) r.metrics.emplace_back(std::nullopt);
      continue;
    }
    const Vector y = tr.states.row(state_of(ch)).transpose() / amp;
    lti::DataStepInfoOptions o;
    o.y_initial = 0.0;
    o.y_final = 1.0;
    o.step_time_s = 0.0;
    const lti::StepInfo si = lti::step_info(tr.t, y, o);
    const double t_end = tr.t[tr.t.size() - 1];
    double sum = 0.0;
    long cnt = 0;
    for (Eigen::Index i = 0; i < y.size(); ++i) {
      if (tr.t[i] >= 0.9 * t_end) {
        sum += y[i];
        ++cnt;
      }
    }
    const double final_error = std::abs(sum / static_cast<double>(cnt) - 1.0);
    if (final_error > u.stability.max_final_error) r.stable = false;
    r.metrics.push_back(si.overshoot_percent);
    r.metrics.push_back(si.settling_time_s);
    r.metrics.push_back(si.rise_time_s);
    r.metrics.emplace_back(final_error * amp);
  }
  if (u.scenarios.tracking) {
    const HoverScenarioTrace tr = simulate(c, plant, HoverScenario{std::nullopt},
                                           stream_seed(seed, static_cast<std::uint64_t>(index), 1000 + k),
                                           std::max(1L, std::lround(0.01 / c.study.dt_s)), with_noise);
    if (!tr.finite || !tr.within_angle) {
      r.stable = false;
      r.metrics.emplace_back(std::nullopt);
      r.metrics.emplace_back(std::nullopt);
    } else {
      double sq = 0.0, mx = 0.0;
      for (Eigen::Index i = 0; i < tr.t.size(); ++i) {
        const sim::PositionReference p = sim::trajectory_reference(*u.scenarios.tracking, tr.t[i], c.study.trajectory_options);
        const double e = (tr.states.col(i).segment<3>(kX) - p.position_m).norm();
        sq += e * e;
        mx = std::max(mx, e);
      }
      r.metrics.emplace_back(std::sqrt(sq / static_cast<double>(tr.t.size())));
      r.metrics.emplace_back(mx);
    }
  }
  return r;
}

}  // namespace

HoverCampaign make_hover_campaign(const io::ConfigNode& root) {
  const std::string study = root.string("study");
  if (study != "hover-6dof") {
    root.at("study").fail(fmt::format("is '{}': quadlab montecarlo supports hover-6dof study files only "
                                      "(the rig-1dof study has no uncertainty model yet)", study));
  }
  HoverCampaign c;
  c.study = studies::load_hover_6dof(root);
  const auto u = root.find("uncertainty");
  if (!u) root.fail("has no uncertainty: section; quadlab montecarlo needs one (docs/montecarlo.md)");
  c.uncertainty = load_hover_uncertainty(*u, c.study);
  c.nominal = nominal_plant(c.study);
  c.parameter_names = sampled_parameter_names(c.uncertainty);
  c.metrics = hover_metrics(c.uncertainty.scenarios);

  const auto& s = c.study;
  const studies::ThesisLoops loops = studies::design_thesis_loops(s.vehicle, s.attitude, s.altitude, s.xy);
  std::optional<studies::CascadeDesign> cascade;
  const studies::BrysonSpec* xy_maxima = &s.xy;
  const studies::BrysonSpec* altitude_maxima = &s.altitude;
  if (c.uncertainty.design == HoverDesign::kRedesign) {
    if (!root.has("redesign")) {
      const io::ConfigNode where = u->find("design") ? u->at("design") : *u;
      where.fail("runs the study's redesign (the default design), but the study file has no redesign: section "
                 "(docs/study-hover-6dof.md); add it, or set uncertainty.design: thesis for the thesis's loops");
    }
    const studies::HoverRedesign re = studies::design_redesign(s, loops);
    c.single_loop_gains = re.gains;
    c.cascade_gains = re.gains;
    cascade = re.cascade;
    xy_maxima = &s.xy_redesign;
    altitude_maxima = &s.altitude_redesign;
  } else {
    c.single_loop_gains = loops.gains();
    c.cascade_gains = c.single_loop_gains;
    cascade = studies::design_cascade(s.vehicle, loops, s.xy, s.cascade_bandwidth_ratio);
  }
  bool needs_cascade = c.uncertainty.scenarios.tracking.has_value();
  for (Channel ch : c.uncertainty.scenarios.steps) needs_cascade = needs_cascade || ch == Channel::kX || ch == Channel::kY;
  if (needs_cascade && !cascade->stable) {
    throw NumericalError(fmt::format("the nominal designed cascade is not stable (largest real part {}); raise "
                                     "cascade.bandwidth_ratio", cascade->poles.real().maxCoeff()));
  }
  c.cascade_gains.K_xy = cascade->K_xy;
  const bool re = c.uncertainty.design == HoverDesign::kRedesign;
  c.controller = {
      {"design", to_string(c.uncertainty.design)},
      {"description",
       re ? "the study's redesign (results.redesign): thesis attitude loop, altitude loop from redesign.altitude, "
            "XY loop of the time-scale-separated cascade from redesign.xy; phi, theta, psi, z steps without the "
            "XY loop, x, y steps and tracking through the cascade"
          : "the thesis's loops (attitude, altitude); x, y steps and tracking through the time-scale-separated "
            "cascade designed from the thesis's XY maxima (the thesis's own XY loop is unstable in cascade)"},
      {"K_att", io::matrix_to_json(c.single_loop_gains.K_att)},
      {"K_alt", io::matrix_to_json(c.single_loop_gains.K_alt)},
      {"K_xy", io::matrix_to_json(c.cascade_gains.K_xy)},
      {"bandwidth_ratio", s.cascade_bandwidth_ratio},
      {"rho", cascade->rho},
      {"altitude_max_states", io::vector_to_json(altitude_maxima->max_states)},
      {"xy_max_states", io::vector_to_json(xy_maxima->max_states)}};
  return c;
}

studies::HoverLoopConfig hover_scenario_config(const HoverCampaign& c, const HoverPlant& plant, const HoverScenario& s,
                                               std::uint64_t noise_seed) {
  return scenario_config(c, plant, s, noise_seed, true);
}

HoverScenarioTrace simulate_hover_scenario(const HoverCampaign& c, const HoverPlant& plant, const HoverScenario& s,
                                           std::uint64_t noise_seed, long record_every) {
  if (!s.channel && !c.uncertainty.scenarios.tracking) throw InputError("the campaign has no tracking scenario");
  return simulate(c, plant, s, noise_seed, record_every, true);
}

RunRecord run_hover_campaign(const HoverCampaign& c, std::uint64_t seed, long index) {
  const std::vector<double> v = sample_parameters(c.uncertainty, seed, static_cast<std::uint64_t>(index));
  RunRecord r = run_with(c, perturbed_plant(c.uncertainty, c.nominal, v), seed, index, true);
  r.parameters = v;
  return r;
}

RunRecord nominal_hover_run(const HoverCampaign& c) {
  RunRecord r = run_with(c, c.nominal, 0, -1, false);
  r.parameters = nominal_parameter_values(c.uncertainty, c.study);
  return r;
}

CampaignDefinition hover_campaign_definition(const HoverCampaign& c, const std::string& study_text, std::uint64_t seed,
                                             long runs) {
  CampaignDefinition d;
  d.id.study = "hover-6dof";
  d.id.study_hash = fnv1a64_hex(study_text);
  d.uncertainty = to_json(c.uncertainty);
  d.controller = c.controller;
  d.id.uncertainty_hash = fnv1a64_hex(d.uncertainty.dump());
  d.id.seed = seed;
  d.id.runs = runs;
  d.parameter_names = c.parameter_names;
  d.nominal_parameters = nominal_parameter_values(c.uncertainty, c.study);
  d.metrics = c.metrics;
  d.nominal = nominal_hover_run(c);
  std::string worst = c.uncertainty.worst_case_metric;
  if (worst.empty()) {
    worst = c.metrics.front().key();
    for (const auto& m : c.metrics)
      if (m.name == "rms_error_m") worst = m.key();
  }
  for (std::size_t i = 0; i < c.metrics.size(); ++i)
    if (c.metrics[i].key() == worst) d.worst_metric = i;
  return d;
}

}  // namespace quadlab::montecarlo
