// The rig-1dof study and `quadlab identify thrust` through the real binary: a short run of the
// bundled study, and bad inputs (exit 2, message naming file, line and field, no partial results).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "cli/cli_runner.h"
#include "report/figure_check.h"

namespace quadlab::testing {
namespace {

namespace fs = std::filesystem;

void replace_once(std::string& s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  ASSERT_NE(p, std::string::npos) << "test setup: '" << from << "' not found";
  s.replace(p, from.size(), to);
}

// A copy of the bundled study in a fresh directory, with the 60 s scenario shortened to 3 s and
// the comparison to 2 s so that the run stays fast, and optional text replacements applied to
// the study file.
using Edits = std::vector<std::pair<std::string, std::string>>;

struct StudyCopy {
  std::string dir, study, out;
  explicit StudyCopy(const Edits& edits = {}) {
    dir = temp_dir();
    for (const char* f : {"thrust_motor4.csv", "thrust_motor2.csv", "synthetic_log.tsv"}) {
      fs::copy_file(source_path(std::string("examples/rig-1dof/") + f), dir + "/" + f);
    }
    std::string y = read_file(source_path("examples/rig-1dof/study.yaml"));
    replace_once(y, "      duration_s: 60", "      duration_s: 3");
    replace_once(y, "  duration_s: 5             # simulated after the step",
                 "  duration_s: 2");
    for (const auto& [a, b] : edits) replace_once(y, a, b);
    study = dir + "/study.yaml";
    write_file(study, y);
    out = dir + "/out";
  }
  CliResult run() const { return run_cli("run " + study + " --out " + out); }
  bool wrote_anything() const { return fs::exists(out); }
};

TEST(CliRig, StudyRunsAndWritesResultsAndSeries) {
  const StudyCopy s;
  const auto r = s.run();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["study"], "rig-1dof");
  const auto res = nlohmann::json::parse(read_file(s.out + "/results.json"));
  for (const char* k : {"identification", "inertia", "model", "design", "discretization",
                        "simulations", "comparison", "validation", "embedded_laws",
                        "explaining_experiment"}) {
    EXPECT_TRUE(res.contains(k)) << k;
  }
  EXPECT_NEAR(res["design"]["K"][0][0].get<double>(), 1.796473, 1e-6);
  EXPECT_NEAR(res["inertia"]["Jx"].get<double>(), 0.01368508, 1e-8);
  EXPECT_TRUE(res["model"]["as_published"].contains("A"));
  EXPECT_TRUE(res["model"]["physical"].contains("B"));
  EXPECT_TRUE(fs::exists(s.out + "/simulations/firmware_schedule.csv"));
  EXPECT_TRUE(fs::exists(s.out + "/discretization/tustin_0.01.csv"));
  EXPECT_TRUE(fs::exists(s.out + "/validation.csv"));
  // the series CSV has a header and one row per control sample (3 s at 10 ms → 301)
  const std::string csv = read_file(s.out + "/simulations/firmware_schedule.csv");
  EXPECT_EQ(csv.rfind("t_s,reference_deg,angle_deg", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 302);
  // Figures (SVG + PNG + CSV, issue 6) and the self-contained report.
  for (const char* stem : {"fig12_motor_curves", "fig13_fit_lines", "fig14_open_loop", "pole_zero_maps",
                           "fig15_closed_loop", "published_vs_physical", "fig16_discrete",
                           "fig17_manual_disturbances", "fig18_reference_schedule", "fig19_schedule_response",
                           "fig19_log_vs_model", "controllers_compared"}) {
    EXPECT_EQ(figure_files_problem(fs::path(s.out) / "figures" / stem), "") << stem;
  }
  const std::string html = read_file(s.out + "/report.html");
  EXPECT_NE(html.find("Can the specs be met on the rig?"), std::string::npos);
  EXPECT_NE(html.find("figures/fig16_discrete.png"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_FALSE(res["spec_check"]["feasible"].get<bool>());  // 25° in 0.3 s: beyond the saturated motors
  EXPECT_GT(res["spec_check"]["min_settling_time_s"].get<double>(), 0.3);
}

TEST(CliRig, RigLogIsByteReproducible) {
  const std::string dir = temp_dir();
  const std::string study = source_path("examples/rig-1dof/study.yaml");
  for (const char* f : {"a.tsv", "b.tsv"}) {
    const auto r = run_cli("rig-log " + study + " --out " + dir + "/" + f);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string a = read_file(dir + "/a.tsv");
  EXPECT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == read_file(dir + "/b.tsv"));
  EXPECT_TRUE(a == read_file(source_path("examples/rig-1dof/synthetic_log.tsv")))
      << "the shipped synthetic log differs from a regeneration";
}

void expect_input_error(const StudyCopy& s, const std::vector<std::string>& parts) {
  const auto r = s.run();
  EXPECT_EQ(r.exit_code, 2) << r.err;
  for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << "missing '" << p << "' in: " << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_FALSE(s.wrote_anything()) << "partial results were written";
}

TEST(CliRig, NonNumericCellNamesDataFileLineAndStudyField) {
  StudyCopy s;
  std::string d = read_file(s.dir + "/thrust_motor4.csv");
  replace_once(d, "1330,559.170", "1330,559,17O");
  replace_once(d, "1330,559,17O", "1330,55x.170");
  write_file(s.dir + "/thrust_motor4.csv", d);
  expect_input_error(s, {"study.yaml:14:11: motors.motor4.data", "thrust_motor4.csv:7",
                         "'55x.170' is not a number"});
}

TEST(CliRig, FewerThanTwoPoints) {
  StudyCopy s;
  write_file(s.dir + "/thrust_motor2.csv", "signal_us,thrust_mN\n1300,568.980\n");
  expect_input_error(s, {"motors.motor2.data", "thrust_motor2.csv", "at least 2 points, got 1"});
}

TEST(CliRig, AllEqualSignals) {
  StudyCopy s;
  write_file(s.dir + "/thrust_motor2.csv", "signal_us,thrust_mN\n1300,568.98\n1300,519.93\n1300,470.88\n");
  expect_input_error(s, {"motors.motor2.data", "thrust_motor2.csv", "all 3 signals are equal"});
}

TEST(CliRig, MissingColumn) {
  const StudyCopy s(Edits{{"    thrust_column: thrust_mN\n    thrust_unit: mN         # the thesis",
                      "    thrust_column: thrust_N\n    thrust_unit: mN         # the thesis"}});
  expect_input_error(s, {"motors.motor4.data", "thrust_motor4.csv: no column 'thrust_N'",
                         "columns: signal_us, thrust_mN"});
}

TEST(CliRig, NegativeMass) {
  const StudyCopy s(Edits{{"body_mass_kg: 0.352", "body_mass_kg: -0.352"}});
  expect_input_error(
      s, {"study.yaml:8:17: rig.body_mass_kg must be a positive number of kilograms, got -0.352"});
}

TEST(CliRig, NonPositiveSampleTimes) {
  const StudyCopy a(Edits{{"sample_time_s: 0.01 ", "sample_time_s: 0 "}});
  expect_input_error(a, {"study.yaml:", "controller.sample_time_s must be a positive number of seconds, got 0"});
  const StudyCopy b(Edits{{"sample_times_s: [0.005, 0.01, 0.1]", "sample_times_s: [0.005, -0.01, 0.1]"}});
  expect_input_error(b, {"discretization.sample_times_s[1] must be a positive number of seconds, got -0.01"});
}

TEST(CliRig, UnknownKeySuggestsAndUnknownStudy) {
  const StudyCopy a(Edits{{"  settling_time_s: 0.3", "  setling_time_s: 0.3"}});
  expect_input_error(a, {"unknown key 'design.setling_time_s'; did you mean 'settling_time_s'?"});
  const StudyCopy b(Edits{{"study: rig-1dof", "study: rig-1dfo"}});
  expect_input_error(b, {"study.yaml:3:8: study must be one of", "did you mean 'rig-1dof'?"});
}

TEST(CliRig, LogWithTimeGoingBackwards) {
  StudyCopy s;
  std::string log = read_file(s.dir + "/synthetic_log.tsv");
  const auto p = log.find("\n1.00\t");
  ASSERT_NE(p, std::string::npos);
  log.replace(p + 1, 4, "0.50");
  write_file(s.dir + "/synthetic_log.tsv", log);
  // header comment lines 1-4, t = 0.00 on line 5: t = 1.00 is line 105
  expect_input_error(s, {"validation.log", "synthetic_log.tsv:105"});
}

TEST(CliRig, LogWithGap) {
  StudyCopy s;
  std::string log = read_file(s.dir + "/synthetic_log.tsv");
  const auto a = log.find("\n2.00\t"), b = log.find("\n3.00\t");
  ASSERT_NE(a, std::string::npos);
  log.erase(a, b - a);
  write_file(s.dir + "/synthetic_log.tsv", log);
  expect_input_error(s, {"validation.log", "synthetic_log.tsv:", "gap of 1.01 s after t = 1.99 s"});
}

TEST(CliRig, IdentifyThrustThesisTable) {
  const auto r = run_cli("identify thrust --data " + source_path("examples/rig-1dof/thrust_motor4.csv") +
                         " --signal signal_us --thrust thrust_mN");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_NEAR(j["slope"].get<double>(), 4.026559e-3, 1e-9);  // N/µs: mN read from the column name
  EXPECT_NEAR(j["intercept"].get<double>(), -4.791070, 1e-6);
  EXPECT_NEAR(j["r2"].get<double>(), 0.998395, 1e-6);
  EXPECT_EQ(j["n"], 11);
  EXPECT_EQ(j["unit"], "N");
  EXPECT_EQ(j["method"], "ols");
  for (const char* k : {"slope_se", "intercept_se"}) EXPECT_GT(j[k].get<double>(), 0.0);
  // explicit unit overrides the suffix: reading the same numbers as N gives 1000× the slope
  const auto n = run_cli("identify thrust --data " + source_path("examples/rig-1dof/thrust_motor4.csv") +
                         " --signal 1 --thrust 2 --thrust-unit N");
  ASSERT_EQ(n.exit_code, 0) << n.err;
  EXPECT_NEAR(n.json()["slope"].get<double>(), 4.026559, 1e-6);
}

TEST(CliRig, IdentifyThrustWeightedAndGrouped) {
  const std::string dir = temp_dir();
  write_file(dir + "/s.csv", "signal,thrust,sigma\n1300,1.0,0.1\n1310,1.2,0.1\n1320,1.39,0.2\n");
  const auto w = run_cli("identify thrust --data " + dir + "/s.csv --signal signal --thrust thrust --sigma sigma");
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_EQ(w.json()["method"], "wls");
  write_file(dir + "/g.csv", "signal,thrust\n1300,1.0\n1300,1.1\n1310,1.2\n1310,1.3\n1320,1.4\n1320,1.6\n");
  const auto g = run_cli("identify thrust --data " + dir + "/g.csv --signal signal --thrust thrust");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const auto j = g.json();
  EXPECT_EQ(j["method"], "wls-grouped");
  EXPECT_EQ(j["groups"].size(), 3u);
  EXPECT_NEAR(j["groups"][0]["sigma_N"].get<double>(), 0.05, 1e-12);  // sd 0.0707 / √2
}

TEST(CliRig, IdentifyThrustBadData) {
  const std::string dir = temp_dir();
  write_file(dir + "/bad.csv", "signal,thrust\n1300,1\n1310,abc\n");
  auto r = run_cli("identify thrust --data " + dir + "/bad.csv --signal signal --thrust thrust");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.csv:3"), std::string::npos) << r.err;
  write_file(dir + "/one.csv", "signal,thrust\n1300,1\n");
  r = run_cli("identify thrust --data " + dir + "/one.csv --signal signal --thrust thrust");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("one.csv: a thrust curve needs at least 2 points, got 1"), std::string::npos) << r.err;
  r = run_cli("identify thrust --data " + dir + "/one.csv --signal signal --thrust nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no column 'nope'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace quadlab::testing
