// Tests of the summary statistics (montecarlo/statistics.h).
#include "quadlab/montecarlo/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace quadlab::montecarlo {
namespace {

TEST(McStatistics, PercentilesAreNumpyType7) {
  // numpy.percentile([1..10], [5, 50, 95]) = 1.45, 5.5, 9.55 (h = 9·p/100, linear interpolation).
  const std::vector<double> x = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_DOUBLE_EQ(percentile(x, 5), 1.45);
  EXPECT_DOUBLE_EQ(percentile(x, 50), 5.5);
  EXPECT_DOUBLE_EQ(percentile(x, 95), 9.55);
  EXPECT_DOUBLE_EQ(percentile(x, 0), 1);
  EXPECT_DOUBLE_EQ(percentile(x, 100), 10);
  EXPECT_DOUBLE_EQ(percentile({3.0}, 95), 3.0);
  EXPECT_THROW(percentile({}, 5), std::invalid_argument);
  EXPECT_THROW(percentile(x, 101), std::invalid_argument);
}

TEST(McStatistics, SummarySkipsMissingValuesAndNamesTheExtremeRuns) {
  const std::vector<std::optional<double>> v = {4.0, std::nullopt, 2.0, 8.0, NAN, 2.0, 8.0};
  const std::vector<long> idx = {10, 11, 12, 13, 14, 15, 16};
  const MetricSummary s = summarize(v, idx);
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 24.0 / 5);
  // Sample variance: Σ(x − 4.8)² / 4 = (0.64 + 7.84 + 10.24 + 7.84 + 10.24) / 4 = 9.2.
  EXPECT_NEAR(s.std, std::sqrt(9.2), 1e-15);
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 8.0);
  EXPECT_EQ(s.min_run, 12);  // first of the ties
  EXPECT_EQ(s.max_run, 13);
  EXPECT_DOUBLE_EQ(s.p50, 4.0);
  EXPECT_DOUBLE_EQ(s.p5, 2.0);
  EXPECT_DOUBLE_EQ(s.p95, 8.0);
  const MetricSummary none = summarize({std::nullopt}, {0});
  EXPECT_EQ(none.count, 0u);
  EXPECT_EQ(none.max_run, -1);
  EXPECT_THROW(summarize({1.0}, {}), std::invalid_argument);
}

TEST(McStatistics, Correlation) {
  const std::vector<double> x = {1, 2, 3, 4, 5};
  EXPECT_NEAR(*correlation(x, {2.0, 4.0, 6.0, 8.0, 10.0}), 1.0, 1e-15);
  EXPECT_NEAR(*correlation(x, {5.0, 4.0, 3.0, 2.0, 1.0}), -1.0, 1e-15);
  // numpy.corrcoef([1, 2, 3, 4], [1, 3, 2, 4]) = 0.8 (Σ dx·dy = 4, Σ dx² = Σ dy² = 5).
  EXPECT_NEAR(*correlation({1, 2, 3, 4}, {1.0, 3.0, 2.0, 4.0}), 0.8, 1e-15);
  EXPECT_FALSE(correlation(x, {1.0, 1.0, 1.0, 1.0, 1.0}));
  EXPECT_FALSE(correlation({1, 2}, {1.0, 2.0}));
  EXPECT_FALSE(correlation(x, {1.0, std::nullopt, std::nullopt, std::nullopt, 2.0}));
  EXPECT_THROW(correlation(x, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace quadlab::montecarlo
