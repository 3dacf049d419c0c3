// Tests of the uncertainty section (montecarlo/uncertainty.h).
#include "quadlab/montecarlo/uncertainty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "quadlab/core/error.h"

namespace quadlab::montecarlo {
namespace {

studies::Hover6dofStudy nominal() {
  studies::Hover6dofStudy s = studies::thesis_study();
  s.vehicle.mass_kg = 1.0;
  return s;
}

HoverUncertainty load(const std::string& yaml) {
  const auto root = io::ConfigNode::load_string(yaml, "campaign.yaml");
  return load_hover_uncertainty(root.at("uncertainty"), nominal());
}

std::string error_of(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(McUncertainty, ReadsDistributionsInTheParameterUnits) {
  const HoverUncertainty u = load(R"(uncertainty:
  parameters:
    mass_kg: {dist: normal, sigma_rel: 0.05}
    Ixx_kg_m2: {dist: uniform, rel: 0.1}
    Kf: {dist: normal, sigma: 1.0e-7, mean: 1.5e-5}
    thrust_offset_N: {dist: uniform, min: -0.05, max: 0.05}
    motor_time_constant_s: {dist: uniform, min: 0, max: 0.03}
  sensor_noise: {position_m: 2 mm, angle_rad: 0.001, velocity_m_s: 0.01, rate_rad_s: 0.5 deg_s}
  scenarios: {steps: [phi, z], step_duration_s: 3, tracking: none}
)");
  ASSERT_EQ(u.parameters.size(), 5u);
  EXPECT_EQ(u.parameters[0].dist.kind, DistributionKind::kNormal);
  EXPECT_DOUBLE_EQ(u.parameters[0].dist.mean, 1.0);
  EXPECT_DOUBLE_EQ(u.parameters[0].dist.sigma, 0.05);
  const double ixx = studies::thesis_study().vehicle.Ixx_kg_m2;
  EXPECT_DOUBLE_EQ(u.parameters[1].dist.min, ixx * 0.9);
  EXPECT_DOUBLE_EQ(u.parameters[1].dist.max, ixx * 1.1);
  EXPECT_DOUBLE_EQ(u.parameters[2].dist.mean, 1.5e-5);
  EXPECT_TRUE(u.parameters[2].per_rotor);
  EXPECT_DOUBLE_EQ(u.noise.position_m, 0.002);
  EXPECT_NEAR(u.noise.rate_rad_s, 0.5 * M_PI / 180, 1e-15);
  EXPECT_FALSE(u.scenarios.tracking);
  EXPECT_EQ(u.scenarios.steps.size(), 2u);
  const auto names = sampled_parameter_names(u);
  const std::vector<std::string> expected = {"mass_kg", "Ixx_kg_m2", "Kf_1", "Kf_2", "Kf_3", "Kf_4",
                                             "thrust_offset_N_1", "thrust_offset_N_2", "thrust_offset_N_3",
                                             "thrust_offset_N_4", "motor_time_constant_s"};
  EXPECT_EQ(names, expected);
  const auto metrics = hover_metrics(u.scenarios);
  ASSERT_EQ(metrics.size(), 8u);
  EXPECT_EQ(metrics[0].key(), "step_phi.overshoot_percent");
  EXPECT_EQ(metrics[3].unit, "rad");
  EXPECT_EQ(metrics[7].key(), "step_z.steady_state_offset");
  EXPECT_EQ(metrics[7].unit, "m");
}

TEST(McUncertainty, DefaultsComeFromTheStudy) {
  const HoverUncertainty u = load("uncertainty:\n  parameters:\n    mass_kg: {dist: normal, sigma_rel: 0.01}\n");
  EXPECT_EQ(u.scenarios.steps.size(), 6u);
  EXPECT_DOUBLE_EQ(u.scenarios.step_duration_s, 10.0);
  ASSERT_TRUE(u.scenarios.tracking);
  EXPECT_EQ(*u.scenarios.tracking, sim::Trajectory::kHelix);
  EXPECT_TRUE(u.saturate_rotors);
  EXPECT_EQ(hover_metrics(u.scenarios).back().key(), "tracking_helix.max_error_m");
}

TEST(McUncertainty, BadInputNamesFileLineAndField) {
  std::string e = error_of("uncertainty:\n  parameters:\n    mass_kg: {dist: gauss, sigma_rel: 0.05}\n");
  EXPECT_NE(e.find("campaign.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("dist must be one of normal, uniform"), std::string::npos) << e;
  e = error_of("uncertainty:\n  parameters:\n    mass_k: {dist: normal, sigma_rel: 0.05}\n");
  EXPECT_NE(e.find("did you mean 'mass_kg'"), std::string::npos) << e;
  e = error_of("uncertainty:\n  parameters:\n    thrust_offset_N: {dist: normal, sigma_rel: 0.05}\n");
  EXPECT_NE(e.find("nominal value, which is 0"), std::string::npos) << e;
  e = error_of("uncertainty:\n  parameters:\n    mass_kg: {dist: normal, sigma_rel: 0.3}\n");
  EXPECT_NE(e.find("must stay positive"), std::string::npos) << e;
  e = error_of("uncertainty:\n  parameters:\n    motor_time_constant_s: {dist: uniform, min: -0.01, max: 0.02}\n");
  EXPECT_NE(e.find("must stay ≥ 0"), std::string::npos) << e;
  e = error_of("uncertainty:\n  parameters:\n    mass_kg: {dist: uniform, min: 1.1, max: 0.9}\n");
  EXPECT_NE(e.find("max must be ≥ min"), std::string::npos) << e;
  e = error_of("uncertainty:\n  parameters:\n    mass_kg: {dist: normal}\n");
  EXPECT_NE(e.find("exactly one of sigma"), std::string::npos) << e;
  e = error_of("uncertainty:\n  parameters:\n    mass_kg: {dist: normal, sigma: 0.01, min: 1}\n");
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  e = error_of("uncertainty:\n  sensor_noise: {angle_rad: -0.1}\n");
  EXPECT_NE(e.find("angle_rad"), std::string::npos) << e;
  e = error_of("uncertainty:\n  scenarios: {steps: []}\n");
  EXPECT_NE(e.find("nothing uncertain"), std::string::npos) << e;
  e = error_of("uncertainty:\n  sensor_noise: {angle_rad: 0.01}\n  scenarios: {steps: [], tracking: none}\n");
  EXPECT_NE(e.find("no scenario"), std::string::npos) << e;
  e = error_of("uncertainty:\n  sensor_noise: {angle_rad: 0.01}\n  scenarios: {steps: [phy]}\n");
  EXPECT_NE(e.find("did you mean 'phi'"), std::string::npos) << e;
  e = error_of("uncertainty:\n  sensor_noise: {angle_rad: 0.01}\n  worst_case_metric: tracking_helix.rms_eror_m\n");
  EXPECT_NE(e.find("did you mean 'tracking_helix.rms_error_m'"), std::string::npos) << e;
}

TEST(McUncertainty, SamplesAreReproducibleAndWithinTheirSupport) {
  const HoverUncertainty u = load(R"(uncertainty:
  parameters:
    mass_kg: {dist: normal, sigma_rel: 0.1, truncate_sigmas: 2}
    Kf: {dist: uniform, rel: 0.2}
)");
  const double kf = studies::thesis_study().vehicle.thrust_coeff_N_s2;
  double mean = 0;
  const int n = 4000;
  for (int run = 0; run < n; ++run) {
    const auto v = sample_parameters(u, 42, run);
    ASSERT_EQ(v.size(), 5u);
    EXPECT_EQ(v, sample_parameters(u, 42, run));
    EXPECT_GE(v[0], 0.8);
    EXPECT_LE(v[0], 1.2);
    for (int i = 1; i < 5; ++i) {
      EXPECT_GE(v[i], 0.8 * kf);
      EXPECT_LT(v[i], 1.2 * kf);
    }
    EXPECT_NE(v[1], v[2]);  // rotors drawn independently
    mean += v[0] / n;
  }
  // Mean of the ±2σ-truncated normal is the mean; standard error 0.1·0.88/√4000 = 0.0014.
  EXPECT_NEAR(mean, 1.0, 0.007);
  EXPECT_NE(sample_parameters(u, 42, 0), sample_parameters(u, 43, 0));
  EXPECT_NE(sample_parameters(u, 42, 0), sample_parameters(u, 42, 1));

  const HoverPlant p = perturbed_plant(u, nominal_plant(nominal()), sample_parameters(u, 42, 0));
  const auto v = sample_parameters(u, 42, 0);
  EXPECT_EQ(p.body.mass_kg, v[0]);
  EXPECT_EQ(p.Kf[3], v[4]);
  EXPECT_EQ(p.Km[0], nominal().vehicle.moment_coeff_N_m_s2);
  EXPECT_THROW(perturbed_plant(u, nominal_plant(nominal()), {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace quadlab::montecarlo
