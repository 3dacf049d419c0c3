// Monte Carlo runs of the hover-6dof study (montecarlo/hover_campaign.h).
#include "quadlab/montecarlo/hover_campaign.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "quadlab/core/error.h"
#include "quadlab/lti/step_info.h"
#include "quadlab/models/mixer.h"
#include "quadlab/sim/integrators.h"

namespace quadlab::montecarlo {
namespace {

using namespace models;  // NOLINT: state index names
using studies::Channel;

// Loop state: 12 plant states, integrators, rotor speeds (as studies::simulate_hover_loop).
constexpr int kDphi = 12, kDtheta = 13, kDpsi = 14, kDz = 15, kDx = 16, kDy = 17, kRotor = 18;
constexpr int kLoopStates = 22;
using LoopVec = Eigen::Matrix<double, kLoopStates, 1>;
using Noise = Eigen::Matrix<double, 12, 1>;

struct Held {
  RotorSpeeds omega_cmd = RotorSpeeds::Zero();
  double phi_c = 0.0, theta_c = 0.0;
  Noise noise = Noise::Zero();
};

class PerturbedLoop {
 public:
  PerturbedLoop(const HoverCampaign& c, const HoverPlant& plant, bool xy_loop)
      : plant_(plant),
        mixer_(c.study.vehicle),
        xy_loop_(xy_loop),
        hover_thrust_(c.study.vehicle.hover_thrust_N()),
        arm_(c.study.vehicle.arm_length_m),
        lag_(plant.motor_time_constant_s >= 0.5 * c.study.dt_s),
        inv_tau_(lag_ ? 1.0 / plant.motor_time_constant_s : 0.0) {
    const studies::HoverGains& g = xy_loop ? c.cascade_gains : c.thesis_gains;
    K_att_ = g.K_att;
    K_alt_ = g.K_alt;
    K_xy_ = g.K_xy;
    if (c.uncertainty.saturate_rotors) limits_ = c.study.rotor_limits;
  }
  bool lag() const { return lag_; }

  Held control(const LoopVec& z, const Noise& n, const studies::HoverReferences& r) const {
    Held h;
    h.noise = n;
    const Noise m = z.head<12>() + n;  // what the controller measures
    if (xy_loop_) {
      Eigen::Matrix<double, 6, 1> e;
      e << m[kX], m[kY], m[kVx], m[kVy], z[kDx], z[kDy];
      const Eigen::Vector2d a = -K_xy_ * e;
      h.phi_c = a[0];
      h.theta_c = a[1];
    } else {
      h.phi_c = r.phi;
      h.theta_c = r.theta;
    }
    Eigen::Matrix<double, 11, 1> ea;
    ea << m[kVx], m[kVy], m[kPhi], m[kTheta], m[kPsi], m[kP], m[kQ], m[kR], z[kDphi], z[kDtheta], z[kDpsi];
    const Eigen::Vector3d mom = -K_att_ * ea;
    const Eigen::Vector3d ez(m[kZ], m[kVz], z[kDz]);
    const double du1 = -(K_alt_ * ez)(0, 0);
    Input6 u;
    u << hover_thrust_ + du1, mom[0], mom[1], mom[2];
    h.omega_cmd = mixer_.allocate(u, limits_).rotor_speeds_rad_s;  // nominal mixer
    return h;
  }

  LoopVec derivative(const LoopVec& z, const Held& h, const studies::HoverReferences& r) const {
    LoopVec dz = LoopVec::Zero();
    RotorSpeeds w = h.omega_cmd;
    if (lag_) {
      w = z.segment<4>(kRotor);
      dz.segment<4>(kRotor) = (h.omega_cmd - w) * inv_tau_;
    }
    const RotorSpeeds w2 = w.cwiseAbs2();
    double F[4];
    for (int i = 0; i < 4; ++i) F[i] = plant_.Kf[i] * w2[i] + plant_.thrust_offset_N[i];
    Input6 u;
    u << F[0] + F[1] + F[2] + F[3], arm_ * (F[3] - F[1]), arm_ * (F[0] - F[2]),
        plant_.Km[0] * w2[0] - plant_.Km[1] * w2[1] + plant_.Km[2] * w2[2] - plant_.Km[3] * w2[3];
    const State6 x = z.head<12>();
    dz.head<12>() = quadrotor_derivative<double>(plant_.body, x, u);
    const Noise& n = h.noise;
    dz[kDphi] = h.phi_c - (z[kPhi] + n[kPhi]);
    dz[kDtheta] = h.theta_c - (z[kTheta] + n[kTheta]);
    dz[kDpsi] = r.psi - (z[kPsi] + n[kPsi]);
    dz[kDz] = r.z - (z[kZ] + n[kZ]);
    dz[kDx] = r.x - (z[kX] + n[kX]);
    dz[kDy] = r.y - (z[kY] + n[kY]);
    return dz;
  }

 private:
  const HoverPlant& plant_;
  Mixer mixer_;
  bool xy_loop_;
  double hover_thrust_, arm_;
  bool lag_;
  double inv_tau_;
  RotorLimits limits_;
  Eigen::Matrix<double, 3, 11> K_att_;
  Eigen::Matrix<double, 1, 3> K_alt_;
  Eigen::Matrix<double, 2, 6> K_xy_;
};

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

HoverScenarioTrace simulate(const HoverCampaign& c, const HoverPlant& plant, const HoverScenario& s,
                            std::uint64_t noise_seed, long record_every, bool with_noise) {
  if (record_every < 1) record_every = 1;
  const HoverUncertainty& u = c.uncertainty;
  const bool xy = !s.channel || *s.channel == Channel::kX || *s.channel == Channel::kY;
  const PerturbedLoop loop(c, plant, xy);
  const double dt = c.study.dt_s;
  const double duration = s.channel ? u.scenarios.step_duration_s : u.scenarios.tracking_duration_s;
  const long steps = std::lround(duration / dt);
  const auto refs = [&](double t) {
    if (s.channel) return step_reference(*s.channel, amplitude_of(c, *s.channel));
    const sim::PositionReference p = sim::trajectory_reference(*u.scenarios.tracking, t, c.study.trajectory_options);
    studies::HoverReferences r;
    r.x = p.position_m.x();
    r.y = p.position_m.y();
    r.z = p.position_m.z();
    return r;
  };
  // Noise standard deviations in state order.
  Noise sigma;
  sigma << u.noise.position_m, u.noise.position_m, u.noise.position_m, u.noise.velocity_m_s, u.noise.velocity_m_s,
      u.noise.velocity_m_s, u.noise.angle_rad, u.noise.angle_rad, u.noise.angle_rad, u.noise.rate_rad_s,
      u.noise.rate_rad_s, u.noise.rate_rad_s;
  const bool noisy = with_noise && u.noise.any();
  Rng rng(noise_seed);

  LoopVec z = LoopVec::Zero();
  z.segment<4>(kRotor).setConstant(c.study.vehicle.hover_rotor_speed_rad_s());
  HoverScenarioTrace tr;
  std::vector<double> ts{0.0};
  std::vector<State6> xs{State6::Zero()};
  Noise n = Noise::Zero();
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (noisy) {
      for (int i = 0; i < 12; ++i) n[i] = sigma[i] > 0.0 ? sigma[i] * rng.normal() : 0.0;
    }
    const Held h = loop.control(z, n, refs(t));
    sim::rk4_step([&](double tau, const LoopVec& v) { return loop.derivative(v, h, refs(tau)); }, t, dt, z);
    if (!z.allFinite()) {
      tr.finite = false;
      break;
    }
    const double tilt = std::max(std::abs(z[kPhi]), std::abs(z[kTheta]));
    tr.max_tilt_rad = std::max(tr.max_tilt_rad, tilt);
    if (tilt > u.stability.max_angle_rad) {
      tr.within_angle = false;
      break;
    }
    if ((k + 1) % record_every == 0) {
      ts.push_back(static_cast<double>(k + 1) * dt);
      xs.push_back(z.head<12>());
    }
  }
  tr.t.resize(static_cast<Eigen::Index>(ts.size()));
  tr.states.resize(12, static_cast<Eigen::Index>(ts.size()));
  for (std::size_t i = 0; i < ts.size(); ++i) {
    tr.t[static_cast<Eigen::Index>(i)] = ts[i];
    tr.states.col(static_cast<Eigen::Index>(i)) = xs[i];
  }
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
  c.thesis_gains = loops.gains();
  c.cascade_gains = c.thesis_gains;
  bool needs_cascade = c.uncertainty.scenarios.tracking.has_value();
  for (Channel ch : c.uncertainty.scenarios.steps) needs_cascade = needs_cascade || ch == Channel::kX || ch == Channel::kY;
  if (needs_cascade) {
    const studies::CascadeDesign cd = studies::design_cascade(s.vehicle, loops, s.xy, s.cascade_bandwidth_ratio);
    if (!cd.stable) {
      throw NumericalError(fmt::format("the nominal designed cascade is not stable (largest real part {}); raise "
                                       "cascade.bandwidth_ratio", cd.poles.real().maxCoeff()));
    }
    c.cascade_gains.K_xy = cd.K_xy;
  }
  return c;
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
