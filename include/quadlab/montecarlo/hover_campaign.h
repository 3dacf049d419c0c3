// Monte Carlo runs of the hover-6dof study (docs/montecarlo.md): the study's three LQR-with-
// integral loops (and its time-scale-separated XY cascade) are designed ONCE on the nominal model;
// each run simulates a perturbed nonlinear plant (montecarlo/uncertainty.h) under that fixed
// controller and measures the scenario metrics.
//
// Closed loop of one scenario (RK4 at the study's dt, control held over each step as in
// studies::simulate_hover_loop): loop state = 12 plant states, the 6 controller integrators
// dφ dθ dψ dz dx dy, and 4 rotor speeds when the motor lag is on. The controller sees the state
// plus sensor noise drawn once per step, computes U = [m̄ g + ΔU1, L, M, N] with the NOMINAL mass m̄
// and gains, and allocates it to rotor speeds with the NOMINAL mixer (eq. 3.3) and, with
// saturate_rotors, the study's rotor limits. The plant turns the (lagged) rotor speeds into
// forces with its own per-rotor coefficients:
//   F_i = Kf_i Ω_i² + b_i,  U1 = ΣF_i,  U2 = l (F4 − F2),  U3 = l (F1 − F3),
//   U4 = Km_1 Ω1² − Km_2 Ω2² + Km_3 Ω3² − Km_4 Ω4²
// and integrates eq. 2.33 with its own mass and inertias. A motor time constant below dt/2 is
// simulated as instantaneous (RK4 would be unstable on it).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "quadlab/core/types.h"
#include "quadlab/io/config.h"
#include "quadlab/montecarlo/campaign.h"
#include "quadlab/montecarlo/uncertainty.h"
#include "quadlab/studies/hover_6dof.h"

namespace quadlab::montecarlo {

/// A hover-6dof campaign ready to run: the nominal study, its uncertainty and the fixed
/// controller.
struct HoverCampaign {
  studies::Hover6dofStudy study;     ///< nominal study (controller design model)
  HoverUncertainty uncertainty;      ///< what is perturbed and simulated
  studies::HoverGains thesis_gains;  ///< the thesis loops (φ, θ, ψ, z steps)
  studies::HoverGains cascade_gains; ///< thesis attitude/altitude + designed XY loop (x, y steps, tracking)
  HoverPlant nominal;                ///< nominal plant
  std::vector<std::string> parameter_names;  ///< sampled_parameter_names(uncertainty)
  std::vector<MetricInfo> metrics;           ///< hover_metrics(uncertainty.scenarios)
};

/// Loads the study and its `uncertainty:` section (InputError with file:line:col; a file without
/// the section is an InputError) and designs the controller on the nominal model (NumericalError
/// if a design fails or the designed cascade is unstable).
HoverCampaign make_hover_campaign(const io::ConfigNode& root);

/// One simulated scenario (for tests and figures): samples every `record_every` steps.
struct HoverScenarioTrace {
  Vector t;               ///< [s]
  Matrix states;          ///< 12 × N plant states
  bool finite = true;     ///< the state stayed finite
  bool within_angle = true;  ///< |φ|, |θ| stayed ≤ stability.max_angle_rad (stopped early otherwise)
  double max_tilt_rad = 0.0; ///< max |φ|, |θ| over the simulated steps
};

/// Which scenario: a step of `channel` (amplitude: the study's nonlinear angle or position
/// amplitude) or, when channel is nullopt, the tracking trajectory.
struct HoverScenario {
  std::optional<studies::Channel> channel;  ///< step channel, or nullopt = tracking
};

/// Simulates one scenario of `plant` under the campaign's nominal controller, drawing the sensor
/// noise from Rng(noise_seed). Returns the trace recorded every `record_every` ≥ 1 steps (and t = 0).
HoverScenarioTrace simulate_hover_scenario(const HoverCampaign& c, const HoverPlant& plant, const HoverScenario& s,
                                           std::uint64_t noise_seed, long record_every);

/// Run `index` of the campaign with seed `seed`: samples the parameters (sample_parameters),
/// simulates every scenario (noise of scenario k from stream 1000 + k of stream_seed(seed, index,
/// ·)) and returns its record (metrics in c.metrics order; missing = diverged or not reached).
RunRecord run_hover_campaign(const HoverCampaign& c, std::uint64_t seed, long index);

/// The nominal run: the nominal plant without sensor noise (reference for the distributions).
RunRecord nominal_hover_run(const HoverCampaign& c);

/// The campaign's definition for campaign.h (identity from the study file text and the
/// uncertainty's canonical JSON, parameter and metric names, nominal values, worst-case metric).
CampaignDefinition hover_campaign_definition(const HoverCampaign& c, const std::string& study_text,
                                             std::uint64_t seed, long runs);

}  // namespace quadlab::montecarlo
