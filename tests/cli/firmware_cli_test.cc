// `quadlab firmware` and `quadlab pil` through the real binary: sketches generated from a design
// file and from the rig study (its laws), and bad inputs → exit 2 with a message that names the
// problem and no sketch written. The PIL good run needs the ELF that the ctest fixture
// `firmware_build` makes: it runs as the ctest test `firmware_cli_pil` (firmware/firmware.cmake),
// which passes the ELF in QUADLAB_PIL_ELF; elsewhere it is skipped.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_runner.h"

namespace quadlab::testing {
namespace {

namespace fs = std::filesystem;

// A copy of a source file with text replacements (each must occur).
std::string edited_copy(const std::string& relative,
                        const std::vector<std::pair<std::string, std::string>>& edits,
                        const std::string& dir) {
  std::string y = read_file(source_path(relative));
  for (const auto& [a, b] : edits) {
    const auto p = y.find(a);
    if (p == std::string::npos) throw std::runtime_error("test setup: '" + a + "' not found");
    y.replace(p, a.size(), b);
  }
  const std::string path = dir + "/" + fs::path(relative).filename().string();
  write_file(path, y);
  return path;
}

// The bundled rig study in a fresh directory, shortened like tests/cli/rig_cli_test.cc (the
// 60 s scenario to 3 s, the comparison to 2 s): the firmware runs the study for its design.
std::string short_study(const std::string& dir) {
  for (const char* f : {"thrust_motor4.csv", "thrust_motor2.csv", "synthetic_log.tsv"}) {
    fs::copy_file(source_path(std::string("examples/rig-1dof/") + f), dir + "/" + f);
  }
  return edited_copy("examples/rig-1dof/study.yaml",
                     {{"      duration_s: 60", "      duration_s: 3"},
                      {"  duration_s: 5             # simulated after the step", "  duration_s: 2"}},
                     dir);
}

void expect_input_error(const CliResult& r, const std::vector<std::string>& parts) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  for (const auto& p : parts) {
    EXPECT_NE(r.err.find(p), std::string::npos) << "missing '" << p << "' in: " << r.err;
  }
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(CliFirmware, DesignFileGivesACompleteSketch) {
  const std::string dir = temp_dir() + "/sketch";
  const auto r = run_cli("firmware " + source_path("firmware/test/short_design.yaml") + " --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["law"], "design file");
  EXPECT_EQ(j["timing"]["sample_ticks"], 20000);
  EXPECT_NEAR(j["gains"]["k_angle_us_per_deg"][0].get<double>(), 1.796473, 1e-6);
  for (const char* f : {"quadlab_rig.ino", "esc_timer1.h", "quadlab_gains.h",
                        "src/quadlab_embedded/control_law.h", "src/quadlab_embedded/fast_math.h"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  }
  const std::string h = read_file(dir + "/quadlab_gains.h");
  EXPECT_NE(h.find("{1.79647303f, -2.08494306f},  // k_angle_us_per_deg"), std::string::npos) << h;
  EXPECT_NE(h.find("{3, {{0.5f, 0.0f}, {3.0f, 25.0f}, {5.0f, 0.0f}}}"), std::string::npos) << h;
}

TEST(CliFirmware, RigStudyLawsAreSelectable) {
  const std::string tmp = temp_dir();
  const std::string study = short_study(tmp);
  const auto pp = run_cli("firmware " + study + " --out " + tmp + "/pp");
  ASSERT_EQ(pp.exit_code, 0) << pp.err;
  EXPECT_EQ(pp.json()["law"], "pole_placement");
  EXPECT_NEAR(pp.json()["gains"]["k_angle_us_per_deg"][0].get<double>(), 1.796473, 1e-6);
  EXPECT_EQ(pp.json()["gains"]["k_int_us_per_deg_s"][0], 0.0);
  const auto lqi = run_cli("firmware " + study + " --law lqi --out " + tmp + "/lqi");
  ASSERT_EQ(lqi.exit_code, 0) << lqi.err;
  const auto j = lqi.json();
  EXPECT_EQ(j["law"], "lqi");
  // −K_i·z with z = ∫(r − θ): below the reference motor 4 (raises θ) must go up, motor 2 down.
  EXPECT_LT(j["gains"]["k_int_us_per_deg_s"][0].get<double>(), 0.0);
  EXPECT_GT(j["gains"]["k_int_us_per_deg_s"][1].get<double>(), 0.0);
  const std::string h = read_file(tmp + "/lqi/quadlab_gains.h");
  EXPECT_NE(h.find("law lqi"), std::string::npos);
  EXPECT_NE(h.find("// k_int_us_per_deg_s"), std::string::npos);
}

TEST(CliFirmware, BadInputsAreExitTwoWithAMessage) {
  const std::string tmp = temp_dir();
  const std::string out = tmp + "/sketch";
  // missing design file
  expect_input_error(run_cli("firmware " + tmp + "/nope.yaml --out " + out), {"nope.yaml"});
  // the base signal at the upper limit: the output saturates at the base signal
  const std::string sat = edited_copy("firmware/test/short_design.yaml",
                                      {{"base_signal_us: [1300, 1300]\n  saturation_us",
                                        "base_signal_us: [1400, 1300]\n  saturation_us"}},
                                      tmp);
  expect_input_error(run_cli("firmware " + sat + " --out " + out),
                     {"short_design.yaml", "saturates at the base signal"});
  // gains that pin motor 4 at its limit at the 25° reference
  fs::create_directories(tmp + "/g");
  const std::string gains = edited_copy(
      "firmware/test/short_design.yaml",
      {{"gain_matrix: [[1.796473,", "gain_matrix: [[9.0,"}, {"reference_gain: [1.796473,", "reference_gain: [0.0,"}},
      tmp + "/g");
  expect_input_error(run_cli("firmware " + gains + " --out " + out), {"saturate at the base signal"});
  // a sample time Timer1 cannot make
  fs::create_directories(tmp + "/t");
  const std::string ts = edited_copy("firmware/test/short_design.yaml",
                                     {{"sample_time_s: 0.01", "sample_time_s: 0.0100003"}}, tmp + "/t");
  expect_input_error(run_cli("firmware " + ts + " --out " + out), {"sample_time_s", "ticks"});
  // an unknown key names its line
  fs::create_directories(tmp + "/k");
  const std::string key = edited_copy("firmware/test/short_design.yaml",
                                      {{"  filter_alpha: 0.98", "  filter_alpha: 0.98\n  gain: 3"}},
                                      tmp + "/k");
  expect_input_error(run_cli("firmware " + key + " --out " + out), {"short_design.yaml:", "gain"});
  // a study that is not the rig's, and --law on a plain design file
  write_file(tmp + "/hover.yaml", "study: hover-6dof\n");
  expect_input_error(run_cli("firmware " + tmp + "/hover.yaml --out " + out), {"hover.yaml", "rig-1dof"});
  expect_input_error(
      run_cli("firmware " + source_path("firmware/test/short_design.yaml") + " --law lqi --out " + out),
      {"--law", "study"});
  // an unknown law (CLI11: exit 2)
  const auto r = run_cli("firmware " + source_path("firmware/test/short_design.yaml") +
                         " --law bogus --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bogus"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));  // nothing was written by any of these
}

bool have_pil() { return run_cli("pil --help").exit_code == 0; }

TEST(CliPil, MissingOrInvalidElfIsExitTwo) {
  if (!have_pil()) GTEST_SKIP() << "quadlab was built without simavr (no `pil` command)";
  const std::string tmp = temp_dir();
  const std::string design = source_path("firmware/test/short_design.yaml");
  expect_input_error(run_cli("pil " + design + " --elf " + tmp + "/none.elf"),
                     {"none.elf", "does not exist"});
  expect_input_error(run_cli("pil " + design + " --elf " + design), {"not a readable AVR ELF"});
  expect_input_error(run_cli("pil " + tmp + "/nope.yaml --elf " + design), {"nope.yaml"});
  EXPECT_EQ(run_cli("pil " + design).exit_code, 2);  // --elf is required
}

// A 3.1 s PIL run of the fixture's firmware through the binary (the design's 25° step lasts from
// 0.5 s to 3 s): the JSON the issue asks for, and the files beside it.
TEST(CliPil, ShortRunPrintsTheFiguresAndWritesTheLog) {
  const char* elf = std::getenv("QUADLAB_PIL_ELF");
  if (!elf || !have_pil()) {
    GTEST_SKIP() << "runs as the ctest test firmware_cli_pil (needs the firmware_build fixture)";
  }
  const std::string out = temp_dir();
  const auto r = run_cli("pil " + source_path("firmware/test/short_design.yaml") + " --elf " + elf +
                         " --duration 3.1 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  for (const char* k : {"cycles_per_step_mean", "cycles_per_step_max", "loop_period_s",
                        "loop_jitter_s", "flash_bytes", "ram_bytes", "rms_vs_sil_deg", "stepinfo"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_NEAR(j["loop_period_s"].get<double>(), 0.01, 1e-6);
  EXPECT_LT(j["rms_vs_sil_deg"].get<double>(), 0.2);
  EXPECT_GT(j["cycles_per_step_mean"].get<double>(), 1000.0);
  EXPECT_LE(j["flash_bytes"].get<int>(), 16 * 1024);
  ASSERT_FALSE(j["stepinfo"].is_null());  // the 25° step at 0.5 s is inside the run
  EXPECT_LT(j["stepinfo"]["overshoot_percent"].get<double>(), 3.0);
  EXPECT_EQ(j["plant"].get<std::string>().rfind("linear", 0), 0u);
  const std::string log = read_file(out + "/pil_serial.log");
  EXPECT_EQ(log.rfind("0.000\t0.00\t1300.00\t1300.00\t0.00\t0.00\r\n", 0), 0u) << log.substr(0, 80);
  EXPECT_TRUE(fs::exists(out + "/pil_response.tsv"));
  EXPECT_TRUE(fs::exists(out + "/pil.json"));
}

}  // namespace
}  // namespace quadlab::testing
