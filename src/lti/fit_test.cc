#include "quadlab/lti/fit.h"

#include <gtest/gtest.h>

#include "quadlab/core/error.h"

namespace quadlab::lti {
namespace {

Vector vec(std::initializer_list<double> v) {
  Vector x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x(i++) = d;
  return x;
}

TEST(Fit, HandComputedValues) {
  // y = [1 2 3 4], ŷ = [1 2 3 5]: e = [0 0 0 −1]; ‖e‖ = 1; y − mean = [−1.5 −.5 .5 1.5], ‖·‖ = √5.
  const auto f = fit_metrics(vec({1, 2, 3, 4}), vec({1, 2, 3, 5}));
  ASSERT_TRUE(f.fit_percent);
  EXPECT_NEAR(*f.fit_percent, 100.0 * (1.0 - 1.0 / std::sqrt(5.0)), 1e-12);
  EXPECT_NEAR(f.mae, 0.25, 1e-15);
  EXPECT_NEAR(f.rmse, 0.5, 1e-15);
  EXPECT_NEAR(*f.mae_percent_of_mean_abs, 100.0 * 0.25 / 2.5, 1e-12);
  EXPECT_EQ(f.samples, 4);
}

TEST(Fit, PerfectMeanAndWorseThanMean) {
  const Vector y = vec({0.5, -1, 2, 7, 3});
  EXPECT_NEAR(*fit_metrics(y, y).fit_percent, 100.0, 1e-12);
  EXPECT_NEAR(*fit_metrics(y, Vector::Constant(5, y.mean())).fit_percent, 0.0, 1e-12);
  EXPECT_LT(*fit_metrics(y, -y).fit_percent, 0.0);
}

TEST(Fit, ConstantMeasuredHasNoFitButHasErrors) {
  const auto f = fit_metrics(Vector::Constant(3, 2.0), vec({2, 3, 2}));
  EXPECT_FALSE(f.fit_percent);
  EXPECT_FALSE(f.note.empty());
  EXPECT_NEAR(f.mae, 1.0 / 3.0, 1e-15);
  EXPECT_FALSE(fit_metrics(Vector::Zero(2), Vector::Zero(2)).mae_percent_of_mean_abs);
}

TEST(Fit, RejectsBadSeries) {
  EXPECT_THROW(fit_metrics(Vector(0), Vector(0)), InputError);
  EXPECT_THROW(fit_metrics(Vector::Zero(3), Vector::Zero(2)), InputError);
  EXPECT_THROW(fit_metrics(vec({1, std::nan(""), 2}), Vector::Zero(3)), InputError);
}

}  // namespace
}  // namespace quadlab::lti
