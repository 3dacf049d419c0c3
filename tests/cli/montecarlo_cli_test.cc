// Command-line tests of `quadlab montecarlo` and `quadlab montecarlo merge` (docs/montecarlo.md):
// identical results for any thread count and for shards + merge, refusal of mismatched shards,
// bad inputs → exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/cli_runner.h"

namespace quadlab::testing {
namespace {

// The example campaign with short scenarios (a few seconds of simulation per run).
std::string short_campaign(const std::string& extra_edit_from = "", const std::string& extra_edit_to = "") {
  std::string y = read_file(source_path("examples/montecarlo/hover-6dof-campaign.yaml"));
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"steps: [phi, psi, x, z]", "steps: [phi, z]"},
      {"step_duration_s: 6", "step_duration_s: 1.5"},
      {"tracking_duration_s: 20", "tracking_duration_s: 2"},
      {extra_edit_from, extra_edit_to}};
  for (const auto& [from, to] : edits) {
    if (from.empty()) continue;
    const auto p = y.find(from);
    if (p == std::string::npos) {
      ADD_FAILURE() << "missing " << from;
      continue;
    }
    y.replace(p, from.size(), to);
  }
  const std::string path = temp_dir() + "/campaign.yaml";
  std::ofstream(path) << y;
  return path;
}

TEST(CliMontecarlo, ThreadCountDoesNotChangeTheResults) {
  const std::string study = short_campaign();
  const std::string a = temp_dir(), b = temp_dir();
  const auto r1 = run_cli("montecarlo " + study + " --runs 6 --seed 5 --threads 1 --no-figures --out " + a);
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const auto r2 = run_cli("montecarlo " + study + " --runs 6 --seed 5 --threads 2 --no-figures --out " + b);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(r1.json()["runs_simulated"], 6);
  EXPECT_EQ(r1.json()["design"], "redesign");
  EXPECT_GT(r1.json()["runs_per_second"].get<double>(), 0.0);
  const std::string res = read_file(a + "/results.json");
  ASSERT_FALSE(res.empty());
  EXPECT_EQ(res, read_file(b + "/results.json"));
  EXPECT_EQ(read_file(a + "/runs.json"), read_file(b + "/runs.json"));
  const auto j = nlohmann::json::parse(res);
  EXPECT_EQ(j["study"], "hover-6dof");
  EXPECT_EQ(j["campaign"]["runs"], 6);
  EXPECT_EQ(j["campaign"]["seed"], 5);
  // The campaign says which controller ran: the study's redesign (the example's `design:`).
  EXPECT_EQ(j["controller"]["design"], "redesign");
  EXPECT_EQ(j["uncertainty"]["design"], "redesign");
  EXPECT_EQ(j["controller"]["K_alt"][0].size(), 3u);
  for (const char* k : {"count", "mean", "std", "min", "p5", "p50", "p95", "max", "max_run"})
    EXPECT_TRUE(j["metrics"]["step_phi"]["overshoot_percent"].contains(k)) << k;
  EXPECT_TRUE(j["metrics"]["tracking_helix"]["rms_error_m"].contains("p95"));
  EXPECT_TRUE(j.contains("fraction_stable"));
  EXPECT_EQ(j["worst_case"]["metric"], "tracking_helix.rms_error_m");
  EXPECT_TRUE(j["worst_case"]["parameters"].contains("Kf_3"));
  // A different seed gives different results.
  const std::string c = temp_dir();
  ASSERT_EQ(run_cli("montecarlo " + study + " --runs 6 --seed 6 --no-figures --out " + c).exit_code, 0);
  EXPECT_NE(read_file(c + "/results.json"), res);
}

TEST(CliMontecarlo, ShardsMergeToExactlyTheSingleRun) {
  const std::string study = short_campaign();
  const std::string single = temp_dir(), shards = temp_dir(), merged = temp_dir();
  ASSERT_EQ(run_cli("montecarlo " + study + " --runs 7 --seed 9 --no-figures --out " + single).exit_code, 0);
  for (int k = 0; k < 3; ++k) {
    const auto r = run_cli("montecarlo " + study + " --runs 7 --seed 9 --threads 1 --shard " + std::to_string(k) +
                           "/3 --out " + shards);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.json()["shard"]["index"], k);
  }
  EXPECT_FALSE(std::filesystem::exists(shards + "/results.json"));
  const auto m = run_cli("montecarlo merge " + shards + " --no-figures --out " + merged);
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(m.json()["shards"], 3);
  EXPECT_EQ(read_file(merged + "/results.json"), read_file(single + "/results.json"));
  EXPECT_EQ(read_file(merged + "/runs.json"), read_file(single + "/runs.json"));
  // Files given one by one, in another order: the same.
  const std::string merged2 = temp_dir();
  ASSERT_EQ(run_cli("montecarlo merge " + shards + "/shard-2-of-3.json " + shards + "/shard-0-of-3.json " + shards +
                    "/shard-1-of-3.json --no-figures --out " + merged2).exit_code, 0);
  EXPECT_EQ(read_file(merged2 + "/results.json"), read_file(single + "/results.json"));

  // Missing and duplicate shards → exit 2.
  auto r = run_cli("montecarlo merge " + shards + "/shard-0-of-3.json " + shards + "/shard-2-of-3.json --out " + temp_dir());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("shard 1 of 3"), std::string::npos) << r.err;
  r = run_cli("montecarlo merge " + shards + " " + shards + "/shard-1-of-3.json --out " + temp_dir());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("appears twice"), std::string::npos) << r.err;

  // Shards of another seed, another run count, another uncertainty → exit 2 naming the difference.
  const std::string other = temp_dir();
  ASSERT_EQ(run_cli("montecarlo " + study + " --runs 7 --seed 10 --shard 1/3 --out " + other).exit_code, 0);
  r = run_cli("montecarlo merge " + shards + "/shard-0-of-3.json " + other + "/shard-1-of-3.json " + shards +
              "/shard-2-of-3.json --out " + temp_dir());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("different campaigns (seed 9 vs 10)"), std::string::npos) << r.err;
  const std::string other_runs = temp_dir();
  ASSERT_EQ(run_cli("montecarlo " + study + " --runs 8 --seed 9 --shard 1/3 --out " + other_runs).exit_code, 0);
  r = run_cli("montecarlo merge " + shards + "/shard-0-of-3.json " + other_runs + "/shard-1-of-3.json " + shards +
              "/shard-2-of-3.json --out " + temp_dir());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("runs 7 vs 8"), std::string::npos) << r.err;
  const std::string study2 = short_campaign("mass_kg:   {dist: normal, sigma_rel: 0.05}", "mass_kg:   {dist: normal, sigma_rel: 0.06}");
  const std::string other_unc = temp_dir();
  ASSERT_EQ(run_cli("montecarlo " + study2 + " --runs 7 --seed 9 --shard 1/3 --out " + other_unc).exit_code, 0);
  r = run_cli("montecarlo merge " + shards + "/shard-0-of-3.json " + other_unc + "/shard-1-of-3.json " + shards +
              "/shard-2-of-3.json --out " + temp_dir());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("uncertainty fnv1a64:"), std::string::npos) << r.err;
  // Not a shard file.
  const std::string junk = temp_dir() + "/shard-0-of-1.json";
  std::ofstream(junk) << "{\"format\": \"something\"}";
  r = run_cli("montecarlo merge " + junk + " --out " + temp_dir());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a valid Monte Carlo shard file"), std::string::npos) << r.err;
}

TEST(CliMontecarlo, WritesFigures) {
  const std::string study = short_campaign();
  const std::string out = temp_dir();
  const auto r = run_cli("montecarlo " + study + " --runs 5 --seed 1 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* stem : {"overshoot_histograms", "worst_metric_histogram", "worst_metric_vs_parameter"}) {
    for (const char* ext : {".svg", ".png", ".csv"}) {
      EXPECT_GT(std::filesystem::file_size(out + "/figures/" + stem + ext), 100u) << stem << ext;
    }
  }
  EXPECT_NE(read_file(out + "/figures/overshoot_histograms.svg").find("<svg"), std::string::npos);
}

TEST(CliMontecarlo, BadInputsExitWith2AndSayWhy) {
  const std::string study = short_campaign();
  const std::string out = temp_dir();
  const auto expect2 = [&](const std::string& args, const std::string& text) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(text), std::string::npos) << args << "\n" << r.err;
  };
  const std::string base = "montecarlo " + study + " --seed 1 --no-figures --out " + out;
  expect2(base + " --runs 0", "--runs must be a positive whole number, got 0");
  expect2(base + " --runs=-5", "--runs must be a positive whole number, got -5");
  expect2(base + " --runs 4 --threads 0", "--threads must be at least 1, got 0");
  expect2(base + " --runs 4 --shard 4/4", "--shard must be K/N");
  expect2(base + " --runs 4 --shard 1/0", "--shard must be K/N");
  expect2(base + " --runs 4 --shard two/4", "--shard must be K/N");
  expect2(base + " --runs 4 --shard 1-4", "--shard must be K/N");
  expect2(base + " --runs 4 --shard 0/5", "more shards (5) than runs (4)");
  expect2("montecarlo " + study + " --runs 4 --out " + out, "--seed S is required");
  expect2("montecarlo " + study + " --seed 1 --out " + out, "--runs N is required");
  expect2(base + " --runs abc", "");
  // Unknown distribution: file:line:col of the entry.
  const std::string bad = short_campaign("{dist: normal, sigma_rel: 0.05}        # payload", "{dist: lognormal, sigma_rel: 0.05}        # payload");
  const auto r = run_cli("montecarlo " + bad + " --runs 2 --seed 1 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("campaign.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("uncertainty.parameters.mass_kg.dist must be one of normal, uniform, got 'lognormal'"),
            std::string::npos) << r.err;
  // An unknown design.
  const std::string bad_design = short_campaign("  design: redesign ", "  design: redesgn ");
  const auto rd = run_cli("montecarlo " + bad_design + " --runs 2 --seed 1 --out " + out);
  EXPECT_EQ(rd.exit_code, 2);
  EXPECT_NE(rd.err.find("uncertainty.design must be one of redesign, thesis, got 'redesgn'"), std::string::npos)
      << rd.err;
  // A study without an uncertainty section.
  expect2("montecarlo " + source_path("examples/hover-6dof/study.yaml") + " --runs 2 --seed 1 --out " + out,
          "has no uncertainty: section");
  EXPECT_FALSE(std::filesystem::exists(out + "/results.json"));
}

}  // namespace
}  // namespace quadlab::testing
