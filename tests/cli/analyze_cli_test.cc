#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cli/cli_runner.h"

namespace quadlab::testing {
namespace {

std::string write_csv(const std::string& text) {
  const std::string path = temp_dir() + "/fit.csv";
  std::ofstream(path) << text;
  return path;
}

TEST(CliAnalyze, FitOfHandComputedColumns) {
  // y = [1 2 3 4], ŷ = [1 2 3 5]: fit = 100(1 − 1/√5), MAE 0.25, RMSE 0.5.
  const auto path = write_csv("y;yhat\n1;1\n2;2\n3;3\n4;5\n");
  const auto r = run_cli("analyze fit --data " + path + " --measured y --model yhat");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_NEAR(j["fit_percent"].get<double>(), 100 * (1 - 1 / std::sqrt(5.0)), 1e-12);
  EXPECT_NEAR(j["mae"].get<double>(), 0.25, 1e-15);
  EXPECT_NEAR(j["rmse"].get<double>(), 0.5, 1e-15);
  // Columns by number.
  EXPECT_EQ(run_cli("analyze fit --data " + path + " --measured 1 --model 2").exit_code, 0);
}

TEST(CliAnalyze, ConstantMeasuredGivesNullFitWithNote) {
  const auto path = write_csv("2,2\n2,3\n2,2\n");
  const auto r = run_cli("analyze fit --data " + path + " --measured 1 --model 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.json()["fit_percent"].is_null());
  EXPECT_FALSE(r.json()["notes"].empty());
}

TEST(CliAnalyze, BadInputs) {
  auto r = run_cli("analyze fit --data /nonexistent.csv --measured 1 --model 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent.csv"), std::string::npos) << r.err;
  const auto path = write_csv("a,b\n1,2\n");
  r = run_cli("analyze fit --data " + path + " --measured a --model c");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no column 'c'"), std::string::npos) << r.err;
  r = run_cli("analyze fit --data " + path + " --measured a");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(run_cli("analyze fit --help").out.find("--measured"), std::string::npos);
}

}  // namespace
}  // namespace quadlab::testing
