// Tests of the hover-6dof Monte Carlo runs and the campaign engine (montecarlo/hover_campaign.h,
// montecarlo/campaign.h).
#include "quadlab/montecarlo/hover_campaign.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "quadlab/core/error.h"
#include "quadlab/io/json.h"

namespace quadlab::montecarlo {
namespace {

// The example campaign's study part (everything before its uncertainty: section).
std::string bundled_study() {
  std::ifstream f(std::string(QUADLAB_SOURCE_DIR) + "/examples/montecarlo/hover-6dof-campaign.yaml");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = ss.str();
  const auto p = s.find("\nuncertainty:");
  EXPECT_NE(p, std::string::npos);
  return s.substr(0, p + 1);
}

HoverCampaign campaign(const std::string& section, const std::string& study = bundled_study()) {
  return make_hover_campaign(io::ConfigNode::load_string(study + "\nuncertainty:\n" + section, "campaign.yaml"));
}

// A fast campaign: two short steps, no tracking.
const char* kShort = R"(  parameters:
    mass_kg: {dist: normal, sigma_rel: 0.05}
    Ixx_kg_m2: {dist: uniform, rel: 0.2}
    Kf: {dist: normal, sigma_rel: 0.03}
    thrust_offset_N: {dist: uniform, min: -0.03, max: 0.03}
  sensor_noise: {angle_rad: 0.001, position_m: 0.001}
  scenarios: {steps: [phi, z], step_duration_s: 3, tracking: none}
  worst_case_metric: step_z.overshoot_percent
)";

const io::Json& golden() {
  static const io::Json g = io::read_json_file(std::string(QUADLAB_SOURCE_DIR) + "/tests/golden/hover/hover_golden.json");
  return g;
}

// Steps of x and z over 10 s (the study's step length), no tracking; `design` appended.
HoverCampaign steps_campaign(const std::string& design) {
  return campaign("  parameters:\n    mass_kg: {dist: normal, sigma_rel: 0.05}\n"
                  "  scenarios: {steps: [x, z], step_duration_s: 10, tracking: none}\n" + design);
}

// The campaign runs the controller the study file selects (default: the redesign). Its nominal
// run (nominal plant, no noise, on the study's simulator) against the scipy goldens of the linear
// loops (tests/golden/hover, make_golden.py): the 1 m z step is linear in U1 at level attitude,
// so only the 1 kHz sampled control and the 5 ms sample grid differ (0.003 points for the
// redesign, 0.015 for the thesis loop): 0.03 percentage points. The x step runs through the
// attitude dynamics of the nonlinear plant (the study: 3.708 % vs 3.735 % linear): 0.05 points.
TEST(McHover, CampaignRunsTheSelectedDesign) {
  const std::size_t x_os = 0, z_os = 4;  // step_x.overshoot_percent, step_z.overshoot_percent
  const HoverCampaign re = steps_campaign("");
  ASSERT_EQ(re.metrics[z_os].key(), "step_z.overshoot_percent");
  EXPECT_EQ(re.uncertainty.design, HoverDesign::kRedesign);
  EXPECT_EQ(re.controller["design"], "redesign");
  EXPECT_EQ(to_json(re.uncertainty)["design"], "redesign");  // part of the campaign's hash
  const RunRecord rn = nominal_hover_run(re);
  ASSERT_TRUE(rn.stable);
  EXPECT_NEAR(*rn.metrics[z_os], golden()["redesign_altitude"]["step"]["overshoot_percent"].get<double>(), 0.03);
  EXPECT_NEAR(*rn.metrics[x_os], golden()["cascade"]["step_x"]["overshoot_percent"].get<double>(), 0.05);
  EXPECT_LT(*rn.metrics[z_os], 5.0);  // Table 3.1
  EXPECT_LT(*rn.metrics[x_os], 5.0);
  // The redesigned altitude gain is the golden one.
  const io::Json& Kg = golden()["redesign_altitude"]["K"];
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(re.single_loop_gains.K_alt(0, j), Kg[0][j].get<double>(), 1e-8 * std::abs(Kg[0][j].get<double>()));

  const HoverCampaign th = steps_campaign("  design: thesis\n");
  EXPECT_EQ(th.controller["design"], "thesis");
  const RunRecord tn = nominal_hover_run(th);
  ASSERT_TRUE(tn.stable);
  EXPECT_NEAR(*tn.metrics[z_os], golden()["step"]["z"]["overshoot_percent"].get<double>(), 0.03);
  EXPECT_GT(*tn.metrics[z_os], 5.0);  // the thesis's altitude loop misses Table 3.1
  EXPECT_GT(*tn.metrics[x_os], 5.0);  // so does the cascade from the thesis's XY maxima
  EXPECT_NE(to_json(th.uncertainty).dump(), to_json(re.uncertainty).dump());

  // The default design needs the study's redesign: section.
  std::string study = bundled_study();
  const auto p = study.find("\nredesign:");
  ASSERT_NE(p, std::string::npos);
  study.replace(p, 10, "\nredesign_removed:");
  const std::string body = study.substr(0, p) + study.substr(study.find("\nsimulation:"));
  try {
    campaign("  parameters:\n    mass_kg: {dist: normal, sigma_rel: 0.05}\n", body);
    ADD_FAILURE() << "ran the redesign without a redesign: section";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no redesign: section"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(campaign("  parameters:\n    mass_kg: {dist: normal, sigma_rel: 0.05}\n  design: thesis\n", body));
  EXPECT_THROW(campaign("  parameters:\n    mass_kg: {dist: normal, sigma_rel: 0.05}\n  design: thesys\n"), InputError);
}

// The campaign's scenario is the study's simulator with the run's plant, noise and stop rule.
TEST(McHover, ScenarioConfigCarriesThePlantNoiseAndStopRule) {
  const HoverCampaign c = campaign(kShort);
  HoverPlant p = c.nominal;
  p.body.mass_kg *= 1.1;
  p.motor_lag.time_constant_s = 0.2 * c.study.dt_s;  // below dt/2: simulated as no lag
  const studies::HoverLoopConfig cfg = hover_scenario_config(c, p, HoverScenario{studies::Channel::kZ}, 42);
  ASSERT_TRUE(cfg.actual_plant.has_value());
  EXPECT_EQ(cfg.actual_plant->body.mass_kg, p.body.mass_kg);
  EXPECT_EQ(cfg.actual_plant->motor_lag.time_constant_s, 0.0);
  EXPECT_EQ(cfg.params.mass_kg, c.study.vehicle.mass_kg);  // the controller keeps the nominal model
  EXPECT_FALSE(cfg.xy_loop);
  EXPECT_EQ(cfg.gains.K_alt, c.single_loop_gains.K_alt);
  EXPECT_EQ(cfg.noise.angle_rad, 0.001);
  EXPECT_EQ(cfg.noise_seed, 42u);
  EXPECT_EQ(cfg.stop_tilt_rad, c.uncertainty.stability.max_angle_rad);
  EXPECT_TRUE(cfg.saturate);
  p.motor_lag.time_constant_s = 0.02;
  EXPECT_EQ(hover_scenario_config(c, p, HoverScenario{studies::Channel::kZ}, 42).actual_plant->motor_lag.time_constant_s,
            0.02);
  EXPECT_TRUE(hover_scenario_config(c, p, HoverScenario{std::nullopt}, 42).xy_loop);  // tracking: cascade
}

TEST(McHover, ParametersChangeThePlantNotTheController) {
  const HoverCampaign c = campaign(kShort);
  HoverPlant heavy = c.nominal;
  heavy.body.mass_kg *= 1.2;
  const HoverScenarioTrace a = simulate_hover_scenario(c, c.nominal, HoverScenario{studies::Channel::kZ}, 1, 5);
  const HoverScenarioTrace b = simulate_hover_scenario(c, heavy, HoverScenario{studies::Channel::kZ}, 1, 5);
  // The controller's hover feed-forward is the nominal m·g: the heavier vehicle first sinks (z
  // grows, NED) relative to the nominal one.
  const Eigen::Index k = 20;  // 0.1 s
  EXPECT_GT(b.states(2, k), a.states(2, k) + 1e-4);
  // Same seed, same noise: identical; another noise seed: different.
  const HoverScenarioTrace a2 = simulate_hover_scenario(c, c.nominal, HoverScenario{studies::Channel::kZ}, 1, 5);
  EXPECT_EQ((a.states - a2.states).cwiseAbs().maxCoeff(), 0.0);
  const HoverScenarioTrace a3 = simulate_hover_scenario(c, c.nominal, HoverScenario{studies::Channel::kZ}, 2, 5);
  EXPECT_GT((a.states - a3.states).cwiseAbs().maxCoeff(), 0.0);
}

TEST(McHover, LargeMotorLagIsDetectedAsUnstable) {
  // The attitude loop has closed-loop poles near −190 rad/s; a 0.3 s rotor lag destroys it.
  const HoverCampaign c = campaign(R"(  parameters:
    motor_time_constant_s: {dist: uniform, min: 0.3, max: 0.4}
  scenarios: {steps: [phi], step_duration_s: 3, tracking: none}
)");
  const RunRecord r = run_hover_campaign(c, 1, 0);
  EXPECT_FALSE(r.stable);
  const RunRecord n = nominal_hover_run(c);
  EXPECT_TRUE(n.stable);
  ASSERT_TRUE(n.metrics[0].has_value());
  EXPECT_LT(*n.metrics[0], 10.0);  // overshoot of the nominal φ step [%]
}

TEST(McHover, RecordsAreIdenticalForAnyThreadCountAndShardSplit) {
  const HoverCampaign c = campaign(kShort);
  const auto run = [&](long i) { return run_hover_campaign(c, 7, i); };
  const long n = 8;
  const auto one = run_campaign(0, n, 1, run);
  const auto two = run_campaign(0, n, 2, run);
  const auto three = run_campaign(0, n, 3, run);
  ASSERT_EQ(one.size(), 8u);
  const CampaignDefinition def = hover_campaign_definition(c, "text", 7, n);
  const std::string ref = shard_to_json(def, Shard{0, 1}, one).dump();
  EXPECT_EQ(shard_to_json(def, Shard{0, 1}, two).dump(), ref);
  EXPECT_EQ(shard_to_json(def, Shard{0, 1}, three).dump(), ref);
  for (long i = 0; i < n; ++i) EXPECT_EQ(one[i].index, i);

  // Shards 0..2 of 3 through their JSON files, merged in any order: the same records and summary.
  std::vector<ShardData> shards;
  for (long k : {2L, 0L, 1L}) {
    const auto [b, e] = shard_runs(n, Shard{k, 3});
    const auto rec = run_campaign(b, e, 2, run);
    shards.push_back(shard_from_json(io::Json::parse(shard_to_json(def, Shard{k, 3}, rec).dump()), "s" + std::to_string(k)));
  }
  const auto [mdef, merged] = merge_shards(shards);
  EXPECT_EQ(shard_to_json(mdef, Shard{0, 1}, merged).dump(), ref);
  EXPECT_EQ(campaign_results(mdef, merged).dump(), campaign_results(def, one).dump());

  // Different campaigns, duplicates and gaps are refused.
  auto other = shards;
  other[1].def.id.seed = 8;
  try {
    merge_shards(other);
    ADD_FAILURE() << "merged different seeds";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("different campaigns (seed 7 vs 8)"), std::string::npos) << e.what();
  }
  auto dup = shards;
  dup[0] = shards[1];
  try {
    merge_shards(dup);
    ADD_FAILURE() << "merged a duplicate";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("appears twice"), std::string::npos) << e.what();
  }
  auto gap = shards;
  gap.pop_back();
  try {
    merge_shards(gap);
    ADD_FAILURE() << "merged with a gap";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shard 1 of 3"), std::string::npos) << e.what();
  }
}

TEST(McHover, SummaryHasTheDistributionsAndTheWorstCase) {
  const HoverCampaign c = campaign(kShort);
  const long n = 6;
  const auto rec = run_campaign(0, n, 2, [&](long i) { return run_hover_campaign(c, 3, i); });
  const CampaignDefinition def = hover_campaign_definition(c, "text", 3, n);
  const io::Json j = campaign_results(def, rec);
  // The φ step of the nonlinear plant does not overshoot within 3 s (0 % in every run); z does
  // (the redesigned altitude loop peaks near 2.1 s).
  EXPECT_EQ(j["metrics"]["step_phi"]["overshoot_percent"]["max"].get<double>(), 0.0);
  const auto& os = j["metrics"]["step_z"]["overshoot_percent"];
  EXPECT_EQ(os["count"], 6);
  const std::size_t z_os = 4;  // step_phi's 4 metrics, then step_z.overshoot_percent
  ASSERT_EQ(def.metrics[z_os].key(), "step_z.overshoot_percent");
  double mx = -1;
  long at = -1;
  for (const auto& r : rec)
    if (*r.metrics[z_os] > mx) {
      mx = *r.metrics[z_os];
      at = r.index;
    }
  EXPECT_EQ(os["max"].get<double>(), mx);
  EXPECT_EQ(os["max_run"].get<long>(), at);
  EXPECT_LT(os["min"].get<double>(), mx);
  EXPECT_LE(os["p5"].get<double>(), os["p50"].get<double>());
  EXPECT_LE(os["p50"].get<double>(), os["p95"].get<double>());
  EXPECT_EQ(j["fraction_stable"].get<double>(), 1.0);
  EXPECT_EQ(j["worst_case"]["metric"], "step_z.overshoot_percent");
  EXPECT_EQ(j["worst_case"]["run"].get<long>(), at);
  EXPECT_EQ(j["worst_case"]["parameters"]["mass_kg"].get<double>(), rec[at].parameters[0]);
  EXPECT_TRUE(j["influence"]["correlation"].contains("Ixx_kg_m2"));
  const auto figs = campaign_figures(def, rec);
  std::string names;
  for (const auto& f : figs) names += f.first + " ";
  ASSERT_EQ(figs.size(), 3u) << names;
  EXPECT_EQ(figs[0].first, "overshoot_histograms");
  EXPECT_EQ(figs[0].second.subplots.size(), 2u);
  for (const auto& f : figs) EXPECT_NO_THROW(report::validate_figure(f.second)) << f.first;
}

TEST(McHover, RunOptionsAndShards) {
  EXPECT_THROW(validate_run_options(0, 1, {}), InputError);
  EXPECT_THROW(validate_run_options(-5, 1, {}), InputError);
  EXPECT_THROW(validate_run_options(10, 0, {}), InputError);
  EXPECT_THROW(validate_run_options(3, 1, Shard{0, 4}), InputError);
  EXPECT_NO_THROW(validate_run_options(10, 2, Shard{3, 4}));
  EXPECT_THROW(parse_shard("4/4"), InputError);
  EXPECT_THROW(parse_shard("1/0"), InputError);
  EXPECT_THROW(parse_shard("-1/4"), InputError);
  EXPECT_THROW(parse_shard("1-4"), InputError);
  EXPECT_THROW(parse_shard("a/4"), InputError);
  EXPECT_THROW(parse_shard("1/"), InputError);
  EXPECT_EQ(parse_shard("3/16").index, 3);
  EXPECT_EQ(parse_shard("3/16").count, 16);
  // Contiguous blocks covering [0, runs) exactly once.
  long next = 0;
  for (long k = 0; k < 7; ++k) {
    const auto [b, e] = shard_runs(23, Shard{k, 7});
    EXPECT_EQ(b, next);
    EXPECT_GE(e - b, 3);
    EXPECT_LE(e - b, 4);
    next = e;
  }
  EXPECT_EQ(next, 23);
}

TEST(McHover, StudyWithoutUncertaintyOrOfAnotherKindIsRefused) {
  try {
    make_hover_campaign(io::ConfigNode::load_string(bundled_study(), "study.yaml"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no uncertainty: section"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_hover_campaign(io::ConfigNode::load_string("study: rig-1dof\n", "rig.yaml")), InputError);
}

}  // namespace
}  // namespace quadlab::montecarlo
