// Command-line tests of the hover-6dof study (quadlab run) and the issue-8 benchmark command.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "cli/cli_runner.h"
#include "report/figure_check.h"
#include "report/xml_check.h"

namespace quadlab::testing {
namespace {

std::string bundled_study() {
  std::ifstream f(source_path("examples/hover-6dof/study.yaml"));
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Writes the bundled study with `edits` applied into a temp dir.
std::string variant(const TextEdits& edits) {
  const std::string path = temp_dir() + "/study.yaml";
  write_file(path, edited(bundled_study(), edits));
  return path;
}

const TextEdits& kShort = short_hover_study_edits();

TEST(CliHover, RunsShortStudyAndWritesResults) {
  const std::string study = variant(kShort);
  const std::string out = temp_dir() + "/out";
  const auto r = run_cli("run " + study + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream f(out + "/results.json");
  ASSERT_TRUE(f.good());
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["study"], "hover-6dof");
  EXPECT_TRUE(j["loops"]["attitude"].contains("K"));
  EXPECT_TRUE(j["step"]["x"].contains("RiseTime0to100"));
  EXPECT_TRUE(std::ifstream(out + "/trajectories/helix.csv").good());
  // Figures (SVG + PNG + CSV) and the self-contained report.
  for (const char* stem : {"step_responses", "pole_maps", "trajectory_circle", "trajectory_helix",
                           "trajectory_complex_helix", "ramp_responses", "sine_responses", "cascade_poles",
                           "cascade_steps", "validity"})
    EXPECT_EQ(figure_files_problem(std::filesystem::path(out) / "figures" / stem), "") << stem;
  std::ifstream h(out + "/report.html");
  ASSERT_TRUE(h.good());
  std::stringstream hs;
  hs << h.rdbuf();
  const std::string html = hs.str();
  EXPECT_EQ(xml_wellformed_error(html.substr(html.find("<svg"), html.find("</svg>") + 6 - html.find("<svg"))), "");
  EXPECT_NE(html.find("figures/step_responses.png"), std::string::npos);
  EXPECT_NE(html.find("attitude loop: (A, B) is not controllable"), std::string::npos) << "attitude-loop warning missing";
  EXPECT_NE(html.find("Requirements (Table 3.1)"), std::string::npos);
  EXPECT_NE(html.find("channels: [phi, x, z]"), std::string::npos) << "study file not echoed";
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_NE(html.find("figures/cascade_steps.png"), std::string::npos);
  EXPECT_NE(html.find("Redesign meeting Table 3.1"), std::string::npos);
}

// The bundled circle (0.2 m/s climb) is followed over 20 s (error over the last 10 s < 1 m).
TEST(CliHover, BundledCircleIsFollowed) {
  auto e = kShort;
  e.push_back({"circle_duration_s: 1", "circle_duration_s: 20"});
  e.push_back({"names: [circle, helix, complex-helix]", "names: [circle]"});
  const std::string out = temp_dir() + "/out";
  const auto r = run_cli("run " + variant(e) + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream f(out + "/results.json");
  const auto c = nlohmann::json::parse(f)["trajectories"]["circle"];
  EXPECT_TRUE(c["followed"].get<bool>()) << c.dump();
  EXPECT_LT(c["max_error_second_half"].get<double>(), 0.5) << c.dump();
  EXPECT_FALSE(c.contains("diagnosis"));
}

// Eq. 4.1 as printed (20 m/s climb): the run succeeds and says the circle is not followed.
TEST(CliHover, PrintedCircleClimbIsReportedNotFollowed) {
  auto e = kShort;
  e.push_back({"circle_duration_s: 1", "circle_duration_s: 20"});
  e.push_back({"circle_climb_rate_m_s: 0.2", "circle_climb_rate_m_s: 20"});
  e.push_back({"names: [circle, helix, complex-helix]", "names: [circle]"});
  const std::string out = temp_dir() + "/out";
  const auto r = run_cli("run " + variant(e) + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream f(out + "/results.json");
  const auto j = nlohmann::json::parse(f);
  const auto& c = j["trajectories"]["circle"];
  EXPECT_FALSE(c["followed"].get<bool>());
  EXPECT_EQ(c["climb_rate_m_s"].get<double>(), 20.0);
  EXPECT_NE(c["diagnosis"].get<std::string>().find("eq. 4.1 as printed"), std::string::npos) << c.dump();
  std::ifstream h(out + "/report.html");
  std::stringstream hs;
  hs << h.rdbuf();
  EXPECT_NE(hs.str().find("Trajectory circle not followed"), std::string::npos);
}

void expect_exit2(const std::vector<std::pair<std::string, std::string>>& edits, const std::string& needle) {
  auto e = kShort;
  e.insert(e.end(), edits.begin(), edits.end());
  const auto r = run_cli("run " + variant(e) + " --out " + temp_dir() + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("study.yaml:"), std::string::npos) << r.err;
}

TEST(CliHover, NonPositiveMassOrInertiaIsExit2) {
  expect_exit2({{"mass_kg: 1.03", "mass_kg: -1.03"}}, "mass_kg");
  expect_exit2({{"Ixx_kg_m2: 0.01683", "Ixx_kg_m2: 0"}}, "Ixx_kg_m2");
}

TEST(CliHover, UnknownChannelIsExit2) { expect_exit2({{"channels: [phi, x, z]", "channels: [phi, w]"}}, "unknown channel 'w'"); }

TEST(CliHover, UnknownTrajectoryIsExit2) {
  expect_exit2({{"names: [circle, helix, complex-helix]", "names: [circle, lemniscate]"}}, "unknown trajectory 'lemniscate'");
}

TEST(CliHover, RotorLimitBelowHoverSpeedIsExit2) {
  expect_exit2({{"max_speed_rad_s: 750", "max_speed_rad_s: 300"}}, "hover rotor speed");
}

TEST(CliHover, BenchSim6dofPrintsRateAndFinalState) {
  const auto r = run_cli("bench sim6dof --steps 2000 --min-time 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_GT(j["steps_per_second"].get<double>(), 0.0);
  ASSERT_EQ(j["final_state"].size(), 16u);
  // After 2 s the helix reference has climbed 0.6 m; the vehicle follows (z < 0 is up).
  EXPECT_LT(j["final_state"][2].get<double>(), -0.1);
  EXPECT_EQ(run_cli("bench sim6dof --steps -5").exit_code, 2);
}

}  // namespace
}  // namespace quadlab::testing
