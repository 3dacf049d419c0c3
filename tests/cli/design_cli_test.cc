// `quadlab design ...` end to end: the thesis results through the real binary, and one test per
// class of rejected input with its exit code (2 input error, 1 numerical failure) and message.
#include <gtest/gtest.h>

#include <cmath>

#include "cli/cli_runner.h"

namespace quadlab::testing {
namespace {

constexpr const char* kRig = R"({"A": [[0, 1], [0, 0]], "B": [[0, 0], [61.78827, -71.70997]]})";
constexpr const char* kDoubleIntegrator =
    R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[1]]})";

void expect_error(const CliResult& r, int code, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << "stderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(CliDesign, SpecsGivesTheRigPoles) {
  const auto r = run_cli("design specs --settling 0.3 --overshoot-pct 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_NEAR(j["zeta"].get<double>(), 0.8260851, 1e-7);
  EXPECT_NEAR(j["wn"].get<double>(), 16.140388, 1e-6);
  EXPECT_NEAR(j["poles"][0][1].get<double>(), 9.095842, 1e-6);
  EXPECT_NEAR(j["exact_settling_time"].get<double>(), 0.246086, 1e-6);
  const auto r4 = run_cli("design specs --settling 0.3 --overshoot-pct 1 --order 4 --factor 3");
  ASSERT_EQ(r4.exit_code, 0) << r4.err;
  EXPECT_NEAR(r4.json()["poles"][2][0].get<double>(), -40.0, 1e-9);
}

TEST(CliDesign, PlaceRigRedundantInputs) {
  const auto r = run_cli("design place --in - --poles '[[-13.333333, 9.095842], [-13.333333, -9.095842]]'", kRig);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto K = r.json()["K"];
  EXPECT_NEAR(K[0][0].get<double>(), 1.796473, 1e-6);
  EXPECT_NEAR(K[0][1].get<double>(), 0.183891, 1e-6);
  EXPECT_NEAR(K[1][0].get<double>(), -2.084943, 1e-6);
  EXPECT_NEAR(K[1][1].get<double>(), -0.213420, 1e-6);
  EXPECT_EQ(r.json()["rank_B"].get<int>(), 1);
}

TEST(CliDesign, LqrDoubleIntegratorAndOptionOverride) {
  auto r = run_cli("design lqr --in -", kDoubleIntegrator);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(r.json()["K"][0][1].get<double>(), std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(r.json()["uncontrollable_modes"].empty());
  r = run_cli("design lqr --in - --r '[[4]]'", kDoubleIntegrator);  // K = [1/2, √(2·…)]
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(r.json()["K"][0][0].get<double>(), 0.5, 1e-12);
}

TEST(CliDesign, LqrAttitudeModelNamesUncontrollableModesAndWarns) {
  const std::string in = R"({
    "A": [[0,0,0,-9.81,0,0,0,0,0,0,0],[0,0,9.81,0,0,0,0,0,0,0,0],[0,0,0,0,0,1,0,0,0,0,0],
          [0,0,0,0,0,0,1,0,0,0,0],[0,0,0,0,0,0,0,1,0,0,0],[0,0,0,0,0,0,-0.742721330956625,0,0,0,0],
          [0,0,0,0,0,0.763125763125763,0,0,0,0,0],[0,0,0,0,0,0,0,0,0,0,0],
          [0,0,-1,0,0,0,0,0,0,0,0],[0,0,0,-1,0,0,0,0,0,0,0],[0,0,0,0,-1,0,0,0,0,0,0]],
    "B": [[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[59.4177064765300,0,0],[0,61.0500610500611,0],
          [0,0,35.2858151023289],[0,0,0],[0,0,0],[0,0,0]],
    "state_names": ["vx","vy","phi","theta","psi","p","q","r","dphi","dtheta","dpsi"]
  })";
  const std::string q =
      "'[[0.1296,0,0,0,0,0,0,0,0,0,0],[0,0.1296,0,0,0,0,0,0,0,0,0],[0,0,32.82806,0,0,0,0,0,0,0,0],"
      "[0,0,0,32.82806,0,0,0,0,0,0,0],[0,0,0,0,0.02533,0,0,0,0,0,0],[0,0,0,0,0,0.10132,0,0,0,0,0],"
      "[0,0,0,0,0,0,0.10132,0,0,0,0],[0,0,0,0,0,0,0,0.10132,0,0,0],[0,0,0,0,0,0,0,0,3282.806,0,0],"
      "[0,0,0,0,0,0,0,0,0,3282.806,0],[0,0,0,0,0,0,0,0,0,0,2.533]]'";
  const auto r = run_cli("design lqr --in - --q " + q + " --r '[[0.25,0,0],[0,0.01,0],[0,0,1]]'", in);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["controllability_rank"].get<int>(), 9);
  ASSERT_EQ(j["uncontrollable_modes"].size(), 2u);
  EXPECT_EQ(j["uncontrollable_modes"][0]["description"].get<std::string>(), "λ = 0: 1·vx − 9.81·dtheta");
  EXPECT_EQ(j["uncontrollable_modes"][1]["description"].get<std::string>(), "λ = 0: 1·vy + 9.81·dphi");
  EXPECT_FALSE(j["warnings"].empty());
  EXPECT_TRUE(j["S_on_controllable_subspace_only"].get<bool>());
  // ψ loop gain (decoupled from the rounded weights above): 1.150811 as eq. 3.44.
  EXPECT_NEAR(j["K"][2][4].get<double>(), 1.150811, 2e-5);
}

TEST(CliDesign, LqiSplitsGains) {
  const auto r = run_cli("design lqi --in -",
                         R"({"A": [[0, 1], [0, 0]], "B": [[0], [-0.970873786407767]], "C": [[1, 0]],
                             "Q": [[1e-6, 0, 0], [0, 0.1296, 0], [0, 0, 100]], "R": [[0.01]]})");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(r.json()["Kx"][0][0].get<double>(), -45.437555, 1e-5);
  EXPECT_NEAR(r.json()["Ki"][0][0].get<double>(), 100.0, 1e-6);
}

TEST(CliDesign, BrysonWeights) {
  const auto r = run_cli("design bryson --max-states '[0.5, null]' --max-inputs '[2]'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_DOUBLE_EQ(r.json()["Q"][0][0].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(r.json()["Q"][1][1].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(r.json()["R"][0][0].get<double>(), 0.25);
}

// ---- rejected inputs, one class per test ------------------------------------------------

TEST(CliDesignRejects, NonPositiveSettlingTime) {
  expect_error(run_cli("design specs --settling -1 --overshoot-pct 5"), 2, "settling time must be a positive");
}

TEST(CliDesignRejects, OvershootOutOfRange) {
  expect_error(run_cli("design specs --settling 1 --overshoot-pct 100"), 2, "overshoot must lie in [0, 100)");
}

TEST(CliDesignRejects, PolesNotClosedUnderConjugation) {
  expect_error(run_cli("design place --in - --poles '[[-1, 2], [-3, 0]]'", kRig), 2,
               "not closed under complex conjugation");
}

TEST(CliDesignRejects, PoleMultiplicityAboveRankB) {
  expect_error(run_cli("design place --in - --poles '[-3, -3]'", kRig), 2,
               "multiplicity 2 but rank(B) = 1");
}

TEST(CliDesignRejects, WrongNumberOfPoles) {
  expect_error(run_cli("design place --in - --poles '[-1, -2, -3]'", kRig), 2, "expected 2 poles");
}

TEST(CliDesignRejects, MalformedPoles) {
  expect_error(run_cli("design place --in - --poles '[[-1, 2, 3], -1]'", kRig), 2, "--poles[0]");
}

TEST(CliDesignRejects, UncontrollablePlantNamesTheMode) {
  expect_error(run_cli("design place --in - --poles '[-1, -2]'",
                       R"({"A": [[-1, 0], [0, 2]], "B": [[1], [0]]})"),
               1, "not controllable (rank 1 of 2)");
  const auto r = run_cli("design place --in - --poles '[-1, -2]'", R"({"A": [[-1, 0], [0, 2]], "B": [[1], [0]]})");
  EXPECT_NE(r.err.find("λ = 2: 1·x2"), std::string::npos) << r.err;
}

TEST(CliDesignRejects, AckerWithSeveralInputs) {
  expect_error(run_cli("design acker --in - --poles '[-1, -2]'", kRig), 2, "acker needs a single input");
}

TEST(CliDesignRejects, RNotPositiveDefinite) {
  expect_error(run_cli("design lqr --in - --r '[[0]]'", kDoubleIntegrator), 2,
               "R must be positive definite");
}

TEST(CliDesignRejects, QNotPositiveSemidefinite) {
  expect_error(run_cli("design lqr --in - --q '[[-1, 0], [0, 1]]'", kDoubleIntegrator), 2,
               "Q must be positive semi-definite");
}

TEST(CliDesignRejects, QNotSymmetric) {
  expect_error(run_cli("design lqr --in - --q '[[1, 0.5], [0, 1]]'", kDoubleIntegrator), 2,
               "Q must be symmetric");
}

TEST(CliDesignRejects, WeightOfWrongShape) {
  expect_error(run_cli("design lqr --in - --q '[[1]]'", kDoubleIntegrator), 2, "Q must be 2x2 but is 1x1");
}

TEST(CliDesignRejects, MissingWeight) {
  expect_error(run_cli("design lqr --in -", R"({"A": [[0]], "B": [[1]], "R": [[1]]})"), 2,
               "<stdin>: missing field 'Q'");
}

TEST(CliDesignRejects, NotStabilizable) {
  expect_error(run_cli("design lqr --in -",
                       R"({"A": [[0.5, 0], [0, -1]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": 1})"),
               1, "(A, B) is not stabilizable");
}

TEST(CliDesignRejects, UndetectableModeOnTheImaginaryAxis) {
  expect_error(run_cli("design lqr --in - --q '[[0, 0], [0, 1]]'", kDoubleIntegrator), 1,
               "eigenvalue on the imaginary axis");
}

TEST(CliDesignRejects, DlqrOfContinuousSystem) {
  expect_error(run_cli("design dlqr --in -", kDoubleIntegrator), 2, "dlqr needs a discrete system");
  expect_error(run_cli("design lqr --in -",
                       R"({"A": [[1]], "B": [[1]], "Ts": 0.1, "Q": [[1]], "R": [[1]]})"),
               2, "use 'design dlqr'");
}

TEST(CliDesignRejects, LqiWeightOfWrongSize) {
  expect_error(run_cli("design lqi --in -",
                       R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "C": [[1, 0]], "Q": [[1, 0], [0, 1]], "R": 1})"),
               2, "Q must be 3x3 (the 2 states followed by the 1 integrators)");
}

TEST(CliDesignRejects, BrysonNonPositiveMaximum) {
  expect_error(run_cli("design bryson --max-states '[1, -2]' --max-inputs '[1]'"), 2,
               "max_states[1] = -2");
  expect_error(run_cli("design bryson --max-states '[1]' --max-inputs '[null]'"), 2,
               "max_inputs[0] is infinite");
}

TEST(CliDesignRejects, FileErrorsNameTheFile) {
  expect_error(run_cli("design lqr --in /nonexistent/plant.json"), 2, "/nonexistent/plant.json");
  expect_error(run_cli("design lqr --in -", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1], [2]], "Q": 1, "R": 1})"),
               2, "<stdin>: B has 3 rows but A has 2");
}

}  // namespace
}  // namespace quadlab::testing
