// The `uncertainty:` section of a hover-6dof study file (docs/montecarlo.md): distributions of the
// plant's uncertain parameters, sensor noise, what each Monte Carlo run simulates and when a run
// counts as stable. The controller is always designed once on the nominal study; only the
// simulated plant (and the measurements) are perturbed.
//
//   uncertainty:
//     parameters:                      # values in the unit of the key (kg, kg·m², s, N, ...)
//       mass_kg:   {dist: normal, sigma_rel: 0.05}       # σ = 5 % of the nominal, mean = nominal
//       Ixx_kg_m2: {dist: uniform, rel: 0.10}            # nominal · [0.9, 1.1]
//       Kf:        {dist: normal, sigma_rel: 0.03}       # each rotor drawn independently
//       thrust_offset_N: {dist: uniform, min: -0.05, max: 0.05}
//       motor_time_constant_s: {dist: uniform, min: 0.01, max: 0.03}
//     sensor_noise: {position_m: 0.005, velocity_m_s: 0.01, angle_rad: 0.002, rate_rad_s: 0.01}
//     scenarios: {steps: [phi, x, z], step_duration_s: 8, tracking: helix, tracking_duration_s: 30}
//     stability: {max_angle_deg: 60, max_final_error: 0.2}
//     saturate_rotors: true
//     worst_case_metric: tracking_helix.rms_error_m
//     design: redesign                 # or thesis: which of the study's controllers runs
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "quadlab/io/config.h"
#include "quadlab/io/json.h"
#include "quadlab/core/random.h"
#include "quadlab/montecarlo/statistics.h"
#include "quadlab/sim/references.h"
#include "quadlab/studies/hover_6dof.h"

namespace quadlab::montecarlo {

/// Shape of a parameter's distribution.
enum class DistributionKind {
  kNormal,   ///< Gaussian, truncated at mean ± truncate_sigmas·σ (samples outside are redrawn)
  kUniform,  ///< uniform on [min, max)
};

/// One distribution, in the unit of its parameter.
struct Distribution {
  DistributionKind kind = DistributionKind::kNormal;  ///< normal or uniform
  double mean = 0.0;             ///< kNormal: mean
  double sigma = 0.0;            ///< kNormal: standard deviation (≥ 0; 0 = constant at the mean)
  double truncate_sigmas = 4.0;  ///< kNormal: samples beyond mean ± this·σ are redrawn
  double min = 0.0;              ///< kUniform: lower bound
  double max = 0.0;              ///< kUniform: upper bound (> min, or = min for a constant)
  /// Smallest value a sample can take (mean − truncate_sigmas·σ, or min).
  double lower() const;
  /// Largest value a sample can take.
  double upper() const;
  /// One sample from `rng` (normal: redrawn until within the truncation; uniform: one draw).
  double sample(Rng& rng) const;
};

/// The plant parameters a campaign can perturb.
enum class HoverParameter {
  kMass,               ///< mass_kg: vehicle mass [kg]
  kIxx,                ///< Ixx_kg_m2 [kg·m²]
  kIyy,                ///< Iyy_kg_m2 [kg·m²]
  kIzz,                ///< Izz_kg_m2 [kg·m²]
  kKf,                 ///< Kf: thrust slope of each rotor [N/(rad/s)²], F_i = Kf_i Ω_i² + b_i
  kKm,                 ///< Km: moment coefficient of each rotor [N·m/(rad/s)²]
  kThrustOffset,       ///< thrust_offset_N: thrust offset b_i of each rotor [N] (nominal 0)
  kMotorTimeConstant,  ///< motor_time_constant_s: first-order rotor lag τ [s] (nominal: the study's)
};

/// One uncertain parameter as written in the study file.
struct UncertainParameter {
  HoverParameter which = HoverParameter::kMass;  ///< the plant parameter it perturbs
  std::string key;        ///< the study-file key: "mass_kg", "Kf", ...
  bool per_rotor = false; ///< Kf, Km, thrust_offset_N: four independent draws (rotors 1–4)
  Distribution dist;      ///< in the unit of `key`
};

/// White Gaussian measurement noise added to the state the controller sees at each control step
/// (standard deviations; 0 = none): the hover simulator's own noise model, studies::SensorNoise.
using SensorNoise = studies::SensorNoise;

/// Which of the study's controllers the campaign runs (`uncertainty.design`).
enum class HoverDesign {
  /// `redesign` (default): the loops that meet Table 3.1 — the thesis attitude loop, the altitude
  /// loop from the study's `redesign.altitude` maxima and the cascade XY loop from `redesign.xy`
  /// (studies::design_redesign).
  kRedesign,
  /// `thesis`: the thesis's attitude and altitude loops; x, y steps and tracking through the
  /// time-scale-separated cascade designed from the thesis's XY maxima (`loops.xy`), since the
  /// thesis's own XY loop is unstable in cascade.
  kThesis,
};
/// "redesign" or "thesis" (the `uncertainty.design` values).
const char* to_string(HoverDesign d);

/// What each run simulates on the nonlinear plant.
struct CampaignScenarios {
  std::vector<studies::Channel> steps;  ///< one step per channel (default: the study's channels)
  double step_duration_s = 10.0;        ///< default: the study's scenarios.step_duration_s
  std::optional<sim::Trajectory> tracking = sim::Trajectory::kHelix;  ///< nullopt: no tracking run
  double tracking_duration_s = 30.0;    ///< [s]
};

/// When a run counts as stable: every scenario stayed finite with |φ|, |θ| ≤ max_angle_rad, and
/// every step ended within max_final_error of its reference (mean of the last 10 % of the run,
/// as a fraction of the step). A scenario that breaks the angle bound is stopped there.
struct StabilityCriteria {
  double max_angle_rad = 60.0 * 3.14159265358979323846 / 180.0;  ///< [rad]
  double max_final_error = 0.2;  ///< fraction of the step amplitude
};

/// The whole `uncertainty:` section, validated, in SI units.
struct HoverUncertainty {
  HoverDesign design = HoverDesign::kRedesign;  ///< the controller the runs use
  std::vector<UncertainParameter> parameters;  ///< in file order
  SensorNoise noise;              ///< noise on what the controller measures
  CampaignScenarios scenarios;    ///< the scenarios each run simulates
  StabilityCriteria stability;    ///< when a run counts as stable
  bool saturate_rotors = true;      ///< allocate through the rotor limits of the study
  std::string worst_case_metric;    ///< "scenario.metric"; empty = tracking RMS error, else first step's overshoot
};

/// The metrics one run produces for `scenarios`, in results order: for each step channel c,
/// step_c.{overshoot_percent [%], settling_time_s (2 % band) [s], rise_time_s (10–90 %) [s],
/// steady_state_offset [rad or m]}; then tracking_<trajectory>.{rms_error_m, max_error_m} (3-D
/// position error). Trajectory names use '_' for '-' ("tracking_complex_helix").
std::vector<MetricInfo> hover_metrics(const CampaignScenarios& scenarios);

/// Reads `uncertainty:` of a hover-6dof study file. `nominal` is the loaded study (nominal values
/// for sigma_rel / rel and the default scenarios). Throws InputError "FILE:LINE:COL: PATH ..." for
/// an unknown key (with a suggestion), unknown distribution, missing bounds, sigma_rel/rel on a
/// parameter whose nominal value is 0, a distribution that can leave the parameter's domain
/// (mass, inertias, Kf, Km must stay > 0; τ ≥ 0), a negative noise level, no scenario, an
/// unknown worst_case_metric; and when nothing is uncertain (no parameter and no noise).
HoverUncertainty load_hover_uncertainty(const io::ConfigNode& section, const studies::Hover6dofStudy& nominal);

/// Canonical JSON of the section (every value after defaults and unit conversion), used for the
/// campaign hash and echoed in results.json.
io::Json to_json(const HoverUncertainty& u);

/// Names of the scalar sampled parameters, in sampling order: "mass_kg", or "Kf_1" … "Kf_4" for a
/// per-rotor parameter.
std::vector<std::string> sampled_parameter_names(const HoverUncertainty& u);

/// Nominal values of the sampled parameters (same order as sampled_parameter_names).
std::vector<double> nominal_parameter_values(const HoverUncertainty& u, const studies::Hover6dofStudy& nominal);

/// The simulated plant of one run: rigid body, per-rotor thrust and moment slopes and thrust
/// offsets, motor lag (SI units) — the hover simulator's studies::HoverPlant.
using HoverPlant = studies::HoverPlant;

/// The nominal plant of the study (equal rotors, no offsets, the study's motor lag).
HoverPlant nominal_plant(const studies::Hover6dofStudy& nominal);

/// Draws the sampled parameters of run `run`: parameter j of the file (all its rotors) from
/// stream j of stream_seed(seed, run, j). Values in sampled_parameter_names order.
std::vector<double> sample_parameters(const HoverUncertainty& u, std::uint64_t seed, std::uint64_t run);

/// The nominal plant with the sampled values `values` (sampled_parameter_names order) applied.
/// Throws std::invalid_argument if the size is wrong.
HoverPlant perturbed_plant(const HoverUncertainty& u, const HoverPlant& nominal, const std::vector<double>& values);

}  // namespace quadlab::montecarlo
