// Outputs and reproducibility of `quadlab run` (issue 9), through the real binary:
//  * results.json carries a `provenance` object (version, SHA-256 of the study and data files,
//    seeds, platform) and two runs of the same study give byte-identical results.json;
//  * a failing run (bad file, or a failure only found while the study runs) leaves the previous
//    run's outputs exactly as they were and says so;
//  * an output that would overwrite an input (the study file, a data file) is refused, exit 2;
//  * `quadlab check` validates without running: the study file, every data file through the
//    run's readers, and the designs with their design-time guard rails;
//  * the numerical guard rails (issue 9) appear in results.json `warnings` and in report.html.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "cli/cli_runner.h"

namespace quadlab::testing {
namespace {

namespace fs = std::filesystem;

void replace_once(std::string& s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  ASSERT_NE(p, std::string::npos) << "test setup: '" << from << "' not found";
  s.replace(p, from.size(), to);
}

// Every regular file below `dir` (relative path → bytes).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read_file(e.path());
  }
  return files;
}

// The SHA-256 of a file by an independent implementation (coreutils sha256sum).
std::string sha256sum(const fs::path& file) {
  const std::string cmd = "sha256sum '" + file.string() + "'";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "";
  char buf[65] = {};
  const std::size_t n = std::fread(buf, 1, 64, p);
  pclose(p);
  return std::string(buf, n);
}

// The bundled rig study with its data files in a fresh directory, shortened (3 s scenario, 1 s
// comparison, no validation log) so that a run takes seconds; `edits` are applied to the text.
using Edits = std::vector<std::pair<std::string, std::string>>;

struct RigStudy {
  fs::path dir, study;
  explicit RigStudy(const Edits& edits = {},
                    const std::string& study_name = "study.yaml") {
    dir = temp_dir();
    for (const char* f : {"thrust_motor4.csv", "thrust_motor2.csv"}) {
      fs::copy_file(source_path(std::string("examples/rig-1dof/") + f), dir / f);
    }
    std::string y = read_file(source_path("examples/rig-1dof/study.yaml"));
    replace_once(y, "      duration_s: 60", "      duration_s: 3");
    replace_once(y, "      duration_s: 12", "      duration_s: 3");
    replace_once(y, "  duration_s: 5             # simulated after the step", "  duration_s: 1");
    y = y.substr(0, y.find("validation:"));
    for (const auto& [a, b] : edits) replace_once(y, a, b);
    study = dir / study_name;
    write_file(study, y);
  }
  CliResult run(const fs::path& out) const {
    return run_cli("run '" + study.string() + "' --out '" + out.string() + "'");
  }
};

TEST(CliRobust, ResultsRecordProvenanceAndTwoRunsAreByteIdentical) {
  const RigStudy s;
  const fs::path out1 = fs::path(temp_dir()) / "a", out2 = fs::path(temp_dir()) / "b";
  const auto r1 = s.run(out1);
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a clock would now differ
  const auto r2 = s.run(out2);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  const std::string a = read_file(out1 / "results.json"), b = read_file(out2 / "results.json");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "results.json differs between two runs of the same study";

  const auto p = nlohmann::json::parse(a).at("provenance");
  EXPECT_EQ(p.at("quadlab_version").get<std::string>().empty(), false);
  EXPECT_TRUE(p.contains("git_describe"));
  EXPECT_EQ(p.at("study").at("file"), s.study.string());
  EXPECT_EQ(p.at("study").at("sha256"), sha256sum(s.study));
  ASSERT_EQ(p.at("data_files").size(), 2u);
  EXPECT_EQ(p["data_files"][0]["field"], "motors.motor4.data");
  EXPECT_EQ(p["data_files"][0]["file"], "thrust_motor4.csv");
  EXPECT_EQ(p["data_files"][0]["sha256"], sha256sum(s.dir / "thrust_motor4.csv"));
  EXPECT_EQ(p["data_files"][1]["sha256"], sha256sum(s.dir / "thrust_motor2.csv"));
  EXPECT_EQ(p.at("seeds").at("simulation.imu.seed"), 1);
  for (const char* k : {"compiler", "os", "arch", "build"}) {
    EXPECT_FALSE(p.at("platform").at(k).get<std::string>().empty()) << k;
  }
  // Nothing that changes between runs: no output directory, no time of day.
  EXPECT_EQ(a.find(out1.string()), std::string::npos);
  for (const char* k : {"date", "time", "timestamp", "wall_clock"}) EXPECT_FALSE(p.contains(k)) << k;

  // A changed seed is recorded (and changes the study's hash).
  const RigStudy s2(Edits{{"    seed: 1", "    seed: 42"}});
  const fs::path out3 = fs::path(temp_dir()) / "c";
  const auto r3 = s2.run(out3);
  ASSERT_EQ(r3.exit_code, 0) << r3.err;
  const auto p3 = nlohmann::json::parse(read_file(out3 / "results.json")).at("provenance");
  EXPECT_EQ(p3.at("seeds").at("simulation.imu.seed"), 42);
  EXPECT_NE(p3.at("study").at("sha256"), p.at("study").at("sha256"));
}

TEST(CliRobust, FailedRunLeavesThePreviousOutputsIntactAndSaysSo) {
  const RigStudy good;
  const fs::path out = fs::path(temp_dir()) / "out";
  const auto r = good.run(out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto before = snapshot(out);
  ASSERT_GT(before.size(), 5u);

  // Invalid file: refused while loading.
  const RigStudy bad_file(Edits{{"settling_time_s: 0.3", "settling_time_s: -0.3"}});
  const auto b1 = bad_file.run(out);
  EXPECT_EQ(b1.exit_code, 2) << b1.err;
  EXPECT_NE(b1.err.find("design.settling_time_s must be a positive number"), std::string::npos) << b1.err;
  EXPECT_NE(b1.err.find("the previous outputs in " + out.string() + " are unchanged"), std::string::npos)
      << b1.err;
  EXPECT_EQ(snapshot(out), before);

  // Well-formed file whose problem shows only while the study runs (indefinite LQR weight).
  const RigStudy bad_run(Edits{{"R: [0.0001, 0.0001]     #", "R: [0.0001, -0.0001]    #"}});
  const auto b2 = bad_run.run(out);
  EXPECT_EQ(b2.exit_code, 2) << b2.err;
  EXPECT_NE(b2.err.find("the previous outputs in " + out.string() + " are unchanged"), std::string::npos)
      << b2.err;
  EXPECT_EQ(snapshot(out), before);
  // No staging or temporary files left behind.
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_NE(e.path().filename().string().rfind(".quadlab-staging", 0), 0u) << e.path();
  }
}

TEST(CliRobust, OutputThatWouldOverwriteAnInputIsRefused) {
  // The study file itself is DIR/results.json and --out is DIR: refused before running.
  {
    const RigStudy s(Edits{}, "results.json");
    const std::string text = read_file(s.study);
    const auto r = s.run(s.dir);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("refusing to write this output: it is the input file"), std::string::npos) << r.err;
    EXPECT_EQ(read_file(s.study), text);
    EXPECT_FALSE(fs::exists(s.dir / "simulations"));
  }
  // A data file has the name of one of the study's outputs under --out (the study's own
  // directory): refused, no output written, the data file unchanged.
  {
    RigStudy s(Edits{{"data: thrust_motor4.csv", "data: simulations/step_25deg.csv"}});
    fs::create_directories(s.dir / "simulations");
    fs::rename(s.dir / "thrust_motor4.csv", s.dir / "simulations/step_25deg.csv");
    const std::string data = read_file(s.dir / "simulations/step_25deg.csv");
    const auto r = s.run(s.dir);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("simulations/step_25deg.csv: refusing to write this output"), std::string::npos)
        << r.err;
    EXPECT_EQ(read_file(s.dir / "simulations/step_25deg.csv"), data);
    EXPECT_FALSE(fs::exists(s.dir / "results.json"));
  }
  // The same through a different spelling of the directory ("sub/.."): still the same file.
  {
    const RigStudy s(Edits{}, "results.json");
    fs::create_directories(s.dir / "sub");
    const auto r = s.run(s.dir / "sub" / "..");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("refusing to write"), std::string::npos) << r.err;
  }
  // `quadlab rig-log --out` naming the study file or a thrust data file.
  {
    const RigStudy s;
    const std::string text = read_file(s.study);
    const auto r = run_cli("rig-log '" + s.study.string() + "' --out '" + s.study.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("refusing to write"), std::string::npos) << r.err;
    EXPECT_EQ(read_file(s.study), text);
    const auto r2 = run_cli("rig-log '" + s.study.string() + "' --out '" + (s.dir / "thrust_motor2.csv").string() + "'");
    EXPECT_EQ(r2.exit_code, 2) << r2.err;
  }
  // --out naming an existing file is an error, not a crash.
  {
    const RigStudy s;
    const auto r = s.run(s.dir / "thrust_motor4.csv");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("the output directory is an existing file"), std::string::npos) << r.err;
  }
}

TEST(CliRobust, CheckValidatesWithoutRunning) {
  const RigStudy s;
  const auto r = run_cli("check '" + s.study.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["study"], "rig-1dof");
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(j["seeds"]["simulation.imu.seed"], 1);
  ASSERT_EQ(j["data_files"].size(), 2u);
  EXPECT_EQ(fs::path(j["data_files"][1]["file"].get<std::string>()).filename().string(), "thrust_motor2.csv");
  const auto h = run_cli("check " + source_path("examples/hover-6dof/study.yaml"));
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_EQ(h.json()["study"], "hover-6dof");
  EXPECT_TRUE(h.json()["seeds"].empty());
}

// The warnings of `j` (results.json or `check` output) with this code and design.
std::vector<nlohmann::json> warnings_of(const nlohmann::json& j, const std::string& code, const std::string& design) {
  std::vector<nlohmann::json> w;
  for (const auto& x : j.at("warnings")) {
    if (x.at("code") == code && x.at("design") == design) w.push_back(x);
  }
  return w;
}

TEST(CliRobust, GuardRailWarningsAreInResultsAndReport) {
  const RigStudy s;
  const fs::path out = fs::path(temp_dir()) / "out";
  const auto r = s.run(out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto R = nlohmann::json::parse(read_file(out / "results.json"));
  ASSERT_TRUE(R.contains("warnings"));
  ASSERT_GE(R["guard_rails_checked"].size(), 20u);
  for (const auto& w : R["warnings"]) {
    for (const char* k : {"code", "message", "value", "threshold", "design", "scenario"}) EXPECT_TRUE(w.contains(k)) << w;
  }
  // The bundled discretization table maps the thesis's closed loop with Tustin at Ts = 0.1 s: its
  // fastest pole |p| = ωn (complex pair, |p| = ωn exactly) is at ωn·Ts/π of Nyquist, above 0.25.
  const auto tustin = warnings_of(R, "tustin_near_nyquist", "pole_placement_thesis");
  ASSERT_EQ(tustin.size(), 1u) << R["warnings"].dump(1);
  EXPECT_EQ(tustin[0]["scenario"], "discretization tustin Ts = 0.1 s");
  EXPECT_NEAR(tustin[0]["value"].get<double>(), R["design"]["wn"].get<double>() * 0.1 / M_PI, 1e-12);
  EXPECT_EQ(tustin[0]["threshold"], 0.25);
  // The poles placed on the physical plant meet the specs on the linear sampled loop but saturate
  // the signals on the rig in the 25° comparison step: the linear claim does not hold there.
  const auto sat = warnings_of(R, "saturation_in_linear_spec", "pole_placement_physical");
  ASSERT_EQ(sat.size(), 1u) << R["warnings"].dump(1);
  EXPECT_EQ(sat[0]["scenario"], "comparison 25° step");
  for (const auto& row : R["comparison"]) {
    if (row["name"] != "pole_placement_physical") continue;
    EXPECT_TRUE(row["meets_specs_linear"].get<bool>());
    EXPECT_GT(row["saturated_fraction"].get<double>(), 0.0);
    EXPECT_EQ(sat[0]["value"], row["saturated_fraction"]);
  }
  // No warning for a comparison row that does not claim the specs, whatever it saturates.
  for (const auto& row : R["comparison"]) {
    if (!row["meets_specs_linear"].get<bool>()) {
      EXPECT_TRUE(warnings_of(R, "saturation_in_linear_spec", row["name"].get<std::string>()).empty()) << row["name"];
    }
  }
  // The report shows them in its Warnings section.
  const std::string html = read_file(out / "report.html");
  EXPECT_NE(html.find("Warnings (numerical guard rails)"), std::string::npos);
  EXPECT_NE(html.find("tustin_near_nyquist"), std::string::npos);
  EXPECT_NE(html.find("saturation_in_linear_spec"), std::string::npos);
  EXPECT_EQ(html.find("Warnings: none"), std::string::npos);
  // `check` computes the designs without simulating: its warnings are the run's design-time ones.
  const auto c = run_cli("check '" + s.study.string() + "'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto C = c.json();
  ASSERT_FALSE(C["warnings"].empty());
  for (const auto& w : C["warnings"]) {
    EXPECT_TRUE(w["scenario"].is_null()) << w;
    EXPECT_NE(std::find(R["warnings"].begin(), R["warnings"].end(), w), R["warnings"].end()) << w;
  }
}

TEST(CliRobust, SlowControllerSampleTimeIsAWarning) {
  // 50 ms instead of the firmware's 10 ms: sampling at 2π/0.05 s is 7.8 times the designed poles'
  // ωn = 16.1 rad/s (below 20).
  const RigStudy s(Edits{{"sample_time_s: 0.01       # the firmware's 10 ms loop", "sample_time_s: 0.05"}});
  const auto c = run_cli("check '" + s.study.string() + "'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto slow = warnings_of(c.json(), "sample_time_too_slow", "pole_placement_thesis");
  ASSERT_EQ(slow.size(), 1u) << c.out;
  EXPECT_EQ(slow[0]["threshold"], 20.0);
  EXPECT_GT(slow[0]["value"].get<double>(), 7.0);
  EXPECT_LT(slow[0]["value"].get<double>(), 8.5);
  // At the bundled 10 ms the same design passes (ratio 39).
  const RigStudy fast;
  EXPECT_TRUE(warnings_of(run_cli("check '" + fast.study.string() + "'").json(), "sample_time_too_slow",
                          "pole_placement_thesis").empty());
}

TEST(CliRobust, CleanStudyReportsNoWarnings) {
  // Faster controller (2 ms), no Tustin map at 0.1 s, a 2° step and wider signal limits: no rail
  // is crossed. The checks still ran, and the report says "none".
  const RigStudy s({{"sample_time_s: 0.01       # the firmware's 10 ms loop", "sample_time_s: 0.002"},
                    {"sample_times_s: [0.005, 0.01, 0.1]", "sample_times_s: [0.005, 0.01]"},
                    {"min_signal_us: 1200", "min_signal_us: 1000"},
                    {"max_signal_us: 1400", "max_signal_us: 1600"},
                    {"comparison:                 # every law", "comparison:\n  step_deg: 2 #"},
                    {"  step_deg: 25\n  step_time_s: 3", "  step_time_s: 3"}});
  const fs::path out = fs::path(temp_dir()) / "out";
  const auto r = s.run(out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto R = nlohmann::json::parse(read_file(out / "results.json"));
  EXPECT_TRUE(R["warnings"].empty()) << R["warnings"].dump(1);
  EXPECT_GE(R["guard_rails_checked"].size(), 20u);
  EXPECT_NE(read_file(out / "report.html").find("Warnings: none."), std::string::npos);
}

TEST(CliRobust, CheckReadsTheLogAndComputesTheDesigns) {
  // The validation log goes through the run's reader and checks (a gap is found by `check`).
  {
    const RigStudy s;
    std::string log;
    for (int k = 0; k < 20; ++k) {
      char line[64];
      std::snprintf(line, sizeof line, "%.2f\t25\t1300\t1300\t0\t0\n", 0.01 * k + (k >= 10 ? 1.0 : 0.0));
      log += line;
    }
    write_file(s.dir / "gap.tsv", log);
    std::string y = read_file(s.study);
    y += "validation:\n  log: gap.tsv\n  format: firmware\n";
    write_file(s.study, y);
    const auto c = run_cli("check '" + s.study.string() + "'");
    EXPECT_EQ(c.exit_code, 2) << c.err;
    EXPECT_NE(c.err.find("validation.log: "), std::string::npos) << c.err;
    EXPECT_NE(c.err.find("gap.tsv:11: time column '1': gap of 1.01 s"), std::string::npos) << c.err;
  }
  // Thrust data whose fitted line is flat give no usable model: found by `check` (it fits and
  // designs), at the motors' position, exit 2, before any simulation.
  {
    const RigStudy s;
    std::string flat;
    for (int u = 1200; u <= 1400; u += 10) flat += std::to_string(u) + ",500\n";
    write_file(s.dir / "thrust_motor4.csv", "signal_us,thrust_mN\n" + flat);
    const auto c = run_cli("check '" + s.study.string() + "'");
    EXPECT_EQ(c.exit_code, 2) << c.err;
    EXPECT_NE(c.err.find("study.yaml:14:"), std::string::npos) << c.err;
    EXPECT_NE(c.err.find("give no usable model: motor4 slope must be a positive finite number, got 0"),
              std::string::npos)
        << c.err;
  }
}

// The bundled hover study, shortened as in the hover CLI tests, with `edits` applied.
std::string hover_study(const Edits& edits) {
  const std::string y = edited(read_file(source_path("examples/hover-6dof/study.yaml")), short_hover_study_edits());
  const std::string path = temp_dir() + "/study.yaml";
  write_file(path, edited(y, edits));
  return path;
}

TEST(CliRobust, HoverGuardRailsInResultsReportAndCheck) {
  const std::string study = hover_study({});
  const fs::path out = fs::path(temp_dir()) / "out";
  const auto r = run_cli("run '" + study + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto R = nlohmann::json::parse(read_file(out / "results.json"));
  // The thesis's XY loop (poles near −562 rad/s) run by the 1 ms control loop: sampling at
  // 2π/0.001 s is only 2π/(0.001·max|p|) ≈ 11 times its fastest pole.
  double wmax = 0.0;
  for (const auto& p : R["loops"]["xy"]["poles"]) wmax = std::max(wmax, std::hypot(p[0].get<double>(), p[1].get<double>()));
  const auto slow = warnings_of(R, "sample_time_too_slow", "xy");
  ASSERT_EQ(slow.size(), 1u) << R["warnings"].dump(1);
  EXPECT_NEAR(slow[0]["value"].get<double>(), 2.0 * M_PI / (0.001 * wmax), 1e-9);
  // The attitude loop's marginal uncontrollable modes (thesis 001 eq. 3.44): its augmented plant
  // is uncontrollable; its Riccati check is not applicable and not run.
  EXPECT_EQ(warnings_of(R, "nearly_uncontrollable", "attitude").size(), 1u);
  for (const auto& c : R["guard_rails_checked"]) {
    EXPECT_FALSE(c["design"] == "attitude" && c["check"] == "riccati") << c;
  }
  // The Table 3.1 scenarios simulate without rotor limits: no saturation warning.
  for (const auto& w : R["warnings"]) EXPECT_NE(w["code"], "saturation_in_linear_spec") << w;
  const std::string html = read_file(out / "report.html");
  EXPECT_NE(html.find("Warnings (numerical guard rails)"), std::string::npos);
  EXPECT_NE(html.find("sample_time_too_slow"), std::string::npos);
  // `check` designs the same loops: the same warnings (all design-time here).
  const auto c = run_cli("check '" + study + "'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.json()["warnings"], R["warnings"]);
  // A 0.5 ms loop samples the XY loop fast enough (ratio 22 > 20).
  const auto f = run_cli("check '" + hover_study({{"dt_s: 0.001 ", "dt_s: 0.0005"}}) + "'");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_TRUE(warnings_of(f.json(), "sample_time_too_slow", "xy").empty()) << f.out;
}

}  // namespace
}  // namespace quadlab::testing
