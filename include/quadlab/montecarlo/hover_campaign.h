// Monte Carlo runs of the hover-6dof study (docs/montecarlo.md): the study's controller — its
// redesign that meets Table 3.1 by default, or the thesis's loops (`uncertainty.design`) — is
// designed ONCE on the nominal model; each run simulates a perturbed nonlinear plant
// (montecarlo/uncertainty.h) under that fixed controller and measures the scenario metrics.
//
// Every scenario is one studies::simulate_hover_loop run (the study's own simulator: RK4 at the
// study's dt, control held over each step) with the run's plant as HoverLoopConfig::actual_plant
// and its sensor noise: the controller sees the state plus noise drawn once per step, computes
// U = [m̄ g + ΔU1, L, M, N] with the NOMINAL mass m̄ and gains and allocates it to rotor speeds with
// the NOMINAL mixer (eq. 3.3) and, with saturate_rotors, the study's rotor limits; the plant turns
// the (lagged) rotor speeds into forces with its own per-rotor coefficients (studies::HoverPlant)
// and integrates eq. 2.33 with its own mass and inertias. A motor time constant below dt/2 is
// simulated as instantaneous (RK4 would be unstable on it). A scenario stops when |φ| or |θ|
// exceeds stability.max_angle_rad or the state is not finite.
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
  HoverUncertainty uncertainty;      ///< what is perturbed and simulated (and uncertainty.design)
  /// Gains of the φ, θ, ψ, z steps (XY loop off). Redesign: thesis attitude loop, redesigned
  /// altitude loop; thesis: the thesis's loops.
  studies::HoverGains single_loop_gains;
  /// Gains of the x, y steps and the tracking run (XY loop feeding the attitude references): as
  /// single_loop_gains with the designed cascade XY loop (redesign: from `redesign.xy`; thesis:
  /// from `loops.xy`, both at cascade.bandwidth_ratio).
  studies::HoverGains cascade_gains;
  /// Which controller ran, for results.json `controller`: {design, description, K_att, K_alt,
  /// K_xy (cascade), bandwidth_ratio, altitude_max_states, xy_max_states}.
  io::Json controller;
  HoverPlant nominal;                ///< nominal plant
  std::vector<std::string> parameter_names;  ///< sampled_parameter_names(uncertainty)
  std::vector<MetricInfo> metrics;           ///< hover_metrics(uncertainty.scenarios)
};

/// Loads the study and its `uncertainty:` section (InputError with file:line:col; a file without
/// the section is an InputError, and so is `design: redesign` (the default) in a study file
/// without a `redesign:` section) and designs the selected controller on the nominal model
/// (NumericalError if a design fails or the designed cascade is unstable).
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

/// The simulator configuration of one scenario: the campaign's controller for that scenario
/// (single_loop_gains or cascade_gains), `plant` as the actual plant (τ < dt/2 → no lag), the
/// campaign's sensor noise with `noise_seed`, rotor limits when saturate_rotors, and the stop
/// rule at stability.max_angle_rad.
studies::HoverLoopConfig hover_scenario_config(const HoverCampaign& c, const HoverPlant& plant, const HoverScenario& s,
                                               std::uint64_t noise_seed);

/// Simulates one scenario of `plant` under the campaign's nominal controller
/// (studies::simulate_hover_loop with hover_scenario_config), drawing the sensor noise from
/// Rng(noise_seed). Returns the trace recorded every `record_every` ≥ 1 steps (and t = 0).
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
