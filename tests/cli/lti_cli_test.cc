#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cli/cli_runner.h"

namespace quadlab::testing {
namespace {

TEST(CliLti, PolesOfBundledRigSystem) {
  const auto r = run_cli("lti poles --in " + source_path("examples/systems/rig_closed_loop.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  ASSERT_EQ(j["poles"].size(), 2u);
  EXPECT_NEAR(j["poles"][1][1].get<double>(), 9.095842, 1e-5);
}

TEST(CliLti, ReadsSystemFromStdin) {
  const auto r = run_cli("lti poles --in -", R"({"A": [[-2]], "B": [[1]]})");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_DOUBLE_EQ(r.json()["poles"][0][0].get<double>(), -2.0);
}

TEST(CliLti, ShapeErrorNamesFileAndFieldWithExitCode2) {
  const auto r = run_cli("lti poles --in -", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1], [2]]})");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("<stdin>: B has 3 rows but A has 2"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(CliLti, MalformedJsonReportsLineAndColumn) {
  const auto r = run_cli("lti poles --in -", "{\n  \"A\": [[1, 2],\n   [3 4]]\n}");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("<stdin>:3:"), std::string::npos) << r.err;
}

TEST(CliLti, MissingFileAndMissingFieldAndNonNumber) {
  auto r = run_cli("lti poles --in /nonexistent/sys.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/sys.json: cannot open"), std::string::npos) << r.err;
  r = run_cli("lti poles --in -", R"({"A": [[1]]})");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing field 'B'"), std::string::npos) << r.err;
  r = run_cli("lti poles --in -", R"({"A": [["x"]], "B": [[1]]})");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("A[0][0] must be a number"), std::string::npos) << r.err;
  r = run_cli("lti poles --in -", R"({"A": [[1e999]], "B": [[1]]})");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("finite"), std::string::npos) << r.err;
}

TEST(CliLti, CtrbRankOfRankDeficientPair) {
  const auto r = run_cli("lti ctrb --in -", R"({"A": [[0, 1], [0, 0]], "B": [[1], [0]]})");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["rank"].get<int>(), 1);
  EXPECT_EQ(r.json()["n"].get<int>(), 2);
}

TEST(CliLti, UnknownOptionIsInputError) {
  const auto r = run_cli("lti poles --bogus 3");
  EXPECT_EQ(r.exit_code, 2);
}


std::string rig() { return source_path("examples/systems/rig_closed_loop.json"); }

// Writes `text` to a fresh temporary file and returns its path.
std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = temp_dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

void expect_input_error(const CliResult& r, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << "stderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(CliLti, C2dTustinReproducesThesis) {
  const auto r = run_cli("lti c2d --in " + rig() + " --method tustin --ts 0.01");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_NEAR(j["A"][1][0].get<double>(), -2.285503, 1e-6);
  EXPECT_NEAR(j["B"][0][0].get<double>(), 0.011428, 1e-6);
  EXPECT_NEAR(j["D"][0][0].get<double>(), 0.0057138, 1e-7);
  EXPECT_DOUBLE_EQ(j["Ts"].get<double>(), 0.01);
}

TEST(CliLti, C2dZohOfDoubleIntegratorAndPrewarp) {
  auto r = run_cli("lti c2d --in " + source_path("examples/systems/double_integrator.json") +
                   " --method zoh --ts 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(r.json()["B"][0][0].get<double>(), 0.125, 1e-15);
  r = run_cli("lti c2d --in " + rig() + " --method tustin --ts 0.01 --prewarp 10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("lti c2d --in " + rig() + " --method foh --ts 0.01");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(r.json()["D"][0][0].get<double>(), 0.00406201065192902, 1e-14);  // scipy 1.10.1
}

TEST(CliLti, StepAndImpulseOnGivenGrid) {
  auto r = run_cli("lti step --in " + source_path("examples/systems/double_integrator.json") +
                   " --t-final 1 --dt 0.5 --states");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = r.json();
  ASSERT_EQ(j["t"].size(), 3u);
  EXPECT_NEAR(j["y"][0][2].get<double>(), 0.5, 1e-14);
  EXPECT_NEAR(j["x"][1][2].get<double>(), 1.0, 1e-14);
  r = run_cli("lti impulse --in - --t-final 1 --dt 0.25", R"({"A": [[-2]], "B": [[2]]})");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = r.json();
  EXPECT_NEAR(j["y"][0][4].get<double>(), 2 * std::exp(-2.0), 1e-13);
}

TEST(CliLti, StepinfoOfRigMatchesThesis) {
  const auto r = run_cli("lti stepinfo --in " + rig());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_NEAR(j["Overshoot"].get<double>(), 1.0000, 1e-4);
  EXPECT_NEAR(j["SettlingTime"].get<double>(), 0.246086, 2.5e-6);
  EXPECT_NEAR(j["PeakTime"].get<double>(), 0.345390, 3.5e-6);
  EXPECT_NEAR(j["RiseTime"].get<double>(), 0.159160, 1.6e-6);
  EXPECT_NEAR(j["DelayTime"].get<double>(), 0.094525, 1e-6);
  // 5 % band and 0–100 % style limits.
  const auto c = run_cli("lti stepinfo --in " + rig() + " --settling-band 0.05 --rise-limits 0.05,0.95");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_LT(c.json()["SettlingTime"].get<double>(), 0.246086);
}

TEST(CliLti, StepinfoOfIntegratorIsNullWithNotes) {
  const auto r = run_cli("lti stepinfo --in " + source_path("examples/systems/double_integrator.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_TRUE(j["SettlingTime"].is_null());
  EXPECT_TRUE(j["Overshoot"].is_null());
  ASSERT_FALSE(j["notes"].empty());
}

TEST(CliLti, StepinfoOnMeasuredTsvWithoutHeader) {
  // The firmware's format: tab-separated, no header (time, r, PWM_4, PWM_2, rate, angle).
  std::string log;
  for (int k = 0; k <= 300; ++k) {
    const double t = 0.01 * k;
    const double angle = t < 1.0 ? 2.0 : 2.0 + 25.0 * (1 - std::exp(-(t - 1.0) / 0.2));
    log += std::to_string(t) + "\t25\t1300\t1300\t0\t" + std::to_string(angle) + "\n";
  }
  const auto path = write_temp("degrau.txt", log);
  const auto r = run_cli("lti stepinfo --data " + path + " --time 1 --output 6 --step-time 1 --y-final 27");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_NEAR(j["y_initial"].get<double>(), 2.0, 1e-6);
  EXPECT_NEAR(j["RiseTime"].get<double>(), 0.2 * std::log(9.0), 2e-3);  // printed to 6 digits, 10 ms
  EXPECT_TRUE(j["RiseTime0to100"].is_null());  // the exponential never reaches the given 27
  EXPECT_DOUBLE_EQ(j["y_final"].get<double>(), 27.0);
}

TEST(CliLti, LsimAndCompareOnLoggedInput) {
  std::string csv = "time,u,y\n";
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    csv += std::to_string(t) + ",1," + std::to_string(1 - std::exp(-2 * t)) + "\n";
  }
  const auto path = write_temp("log.csv", csv);
  const std::string sys = R"({"A": [[-2]], "B": [[2]], "C": [[1]]})";
  auto r = run_cli("lti lsim --in - --data " + path + " --time time --input u", sys);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(r.json()["y"][0][100].get<double>(), 1 - std::exp(-2.0), 1e-12);
  r = run_cli("lti compare --in - --data " + path + " --time time --input u --output y", sys);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_GT(j["fit_percent"].get<double>(), 99.99);  // the log is printed to 6 decimals
  EXPECT_LT(j["mae"].get<double>(), 1e-6);
  EXPECT_EQ(j["samples"].get<int>(), 101);
  r = run_cli("lti lsim --in - --data " + path + " --time 1 --input 2 --hold foh", sys);
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

TEST(CliLti, HelpDescribesOptionsWithUnits) {
  for (const char* cmd : {"c2d", "step", "impulse", "lsim", "stepinfo", "compare"}) {
    const auto r = run_cli(std::string("lti ") + cmd + " --help");
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("[s]"), std::string::npos) << cmd << ": " << r.out;
  }
  EXPECT_NE(run_cli("lti c2d --help").out.find("[rad/s]"), std::string::npos);
}

// ---- one test per bad-input class of issue 2: exit code 2, a message naming file and field ----

TEST(CliLtiBadInput, UnreadableSystemAndDataFiles) {
  expect_input_error(run_cli("lti c2d --in /nonexistent/s.json --ts 0.1"), "/nonexistent/s.json");
  expect_input_error(run_cli("lti lsim --in " + rig() + " --data /nonexistent/log.csv --time 1 --input 2"),
                     "/nonexistent/log.csv");
}

TEST(CliLtiBadInput, MalformedJsonAndMalformedCsv) {
  expect_input_error(run_cli("lti step --in -", "{\"A\": [[1, 2]"), "<stdin>:");
  const auto path = write_temp("bad.csv", "t,u\n0,1\n0.1,x\n");
  expect_input_error(run_cli("lti lsim --in " + rig() + " --data " + path + " --time t --input u"),
                     "bad.csv:3");
}

TEST(CliLtiBadInput, WrongShapes) {
  expect_input_error(run_cli("lti c2d --in - --ts 0.1", R"({"A": [[0, 1], [0, 0]], "B": [[1], [2], [3]]})"),
                     "<stdin>: B has 3 rows but A has 2");
  const auto path = write_temp("log.csv", "t,u1,u2\n0,1,1\n0.1,1,1\n");
  expect_input_error(run_cli("lti lsim --in " + rig() + " --data " + path + " --time t --input u1,u2"),
                     "--input names 2 column(s) but the system has 1 input(s)");
}

TEST(CliLtiBadInput, NanAndInfinity) {
  expect_input_error(run_cli("lti c2d --in - --ts 0.1", R"({"A": [[-1e999]], "B": [[1]]})"), "finite");
  const auto path = write_temp("nan.csv", "t,u\n0,1\n0.1,nan\n");
  const auto r = run_cli("lti lsim --in " + rig() + " --data " + path + " --time t --input u");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nan.csv"), std::string::npos) << r.err;
}

TEST(CliLtiBadInput, EmptyArraysAndEmptyData) {
  expect_input_error(run_cli("lti step --in -", R"({"A": [], "B": []})"), "<stdin>");
  const auto path = write_temp("empty.csv", "");
  const auto r = run_cli("lti stepinfo --data " + path + " --time 1 --output 2");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("empty.csv"), std::string::npos) << r.err;
}

TEST(CliLtiBadInput, UnknownMethodAndHold) {
  expect_input_error(run_cli("lti c2d --in " + rig() + " --method matched --ts 0.01"),
                     "--method: unknown discretization method 'matched'");
  const auto path = write_temp("log.csv", "t,u\n0,1\n0.1,1\n");
  expect_input_error(run_cli("lti lsim --in " + rig() + " --data " + path + " --time t --input u --hold cubic"),
                     "--hold: unknown hold 'cubic'");
}

TEST(CliLtiBadInput, NonPositiveSampleTimeAndDiscreteInput) {
  expect_input_error(run_cli("lti c2d --in " + rig() + " --ts 0"), "rig_closed_loop.json: c2d: the sample time Ts");
  expect_input_error(run_cli("lti c2d --in " + rig() + " --ts -0.01"), "sample time");
  expect_input_error(run_cli("lti c2d --in - --ts 0.1", R"({"A": [[0.5]], "B": [[1]], "Ts": 0.1})"),
                     "already discrete");
  expect_input_error(run_cli("lti step --in - --dt -1", R"({"A": [[-1]], "B": [[1]]})"), "time step");
  expect_input_error(run_cli("lti c2d --in " + rig() + " --method tustin --ts 0.1 --prewarp 40"),
                     "Nyquist");
}

TEST(CliLtiBadInput, MissingColumnAndOutOfRangeChannel) {
  const auto path = write_temp("log.csv", "t,u,y\n0,1,0\n0.1,1,0.5\n0.2,1,1\n");
  expect_input_error(run_cli("lti compare --in " + rig() + " --data " + path +
                             " --time t --input u --output angle"),
                     "no column 'angle'");
  expect_input_error(run_cli("lti stepinfo --in " + rig() + " --output 3"), "output 3 does not exist");
  expect_input_error(run_cli("lti step --in " + rig() + " --input 2"), "input 2 does not exist");
  expect_input_error(run_cli("lti stepinfo --in " + rig() + " --rise-limits 0.9,0.1"), "rise-time limits");
  expect_input_error(run_cli("lti stepinfo --in " + rig() + " --data " + path + " --time t --output y"),
                     "exactly one of --in");
}

TEST(CliLtiBadInput, TimeNotIncreasing) {
  const auto path = write_temp("log.csv", "t,u\n0,1\n0.2,1\n0.1,1\n");
  const auto r = run_cli("lti lsim --in " + rig() + " --data " + path + " --time t --input u");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("log.csv"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace quadlab::testing
