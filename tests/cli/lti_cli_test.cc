#include <gtest/gtest.h>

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

}  // namespace
}  // namespace quadlab::testing
