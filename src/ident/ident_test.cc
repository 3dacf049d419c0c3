// Identification against numpy/scipy goldens (tests/golden/ident/make_golden.py) and the thesis.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "quadlab/core/error.h"
#include "quadlab/ident/inertia.h"
#include "quadlab/ident/least_squares.h"
#include "quadlab/ident/thrust_curve.h"

namespace quadlab::ident {
namespace {

using nlohmann::json;

const json& golden() {
  static const json g = [] {
    std::ifstream in(std::string(QUADLAB_SOURCE_DIR) + "/tests/golden/ident/ident_golden.json");
    return json::parse(in);
  }();
  return g;
}

Vector vec(const json& j) {
  Vector v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v(static_cast<Eigen::Index>(i)) = j[i].get<double>();
  return v;
}

// Two double-precision implementations of the same closed-form fit (ours centred about x̄, numpy
// via a scaled Vandermonde least-squares solve): they agree to ~1e-12 relative; 1e-9 leaves room
// for the conditioning of x ≈ 1300 µs.
constexpr double kRel = 1e-9;
void expect_rel(double a, double b, double rel = kRel) {
  EXPECT_NEAR(a, b, rel * std::max(1.0, std::abs(b))) << a << " vs " << b;
}

void expect_fit(const LineFit& f, const json& g) {
  expect_rel(f.slope, g["slope"]);
  expect_rel(f.intercept, g["intercept"]);
  expect_rel(f.slope_se, g["slope_se"]);
  expect_rel(f.intercept_se, g["intercept_se"]);
  expect_rel(f.r2, g["r2"]);
  const Vector r = vec(g["residuals"]);
  ASSERT_EQ(f.residuals.size(), r.size());
  for (Eigen::Index i = 0; i < r.size(); ++i) EXPECT_NEAR(f.residuals(i), r(i), 1e-8);
}

TEST(LeastSquares, OlsMatchesPolyfitOnThesisTables) {
  for (const char* k : {"thesis_motor4_mN", "thesis_motor2_mN"}) {
    SCOPED_TRACE(k);
    const auto& g = golden()[k];
    const LineFit f = fit_line_ols(vec(g["x"]), vec(g["y"]));
    expect_fit(f, g);
    // scipy.stats.linregress gives the same standard errors
    expect_rel(f.slope_se, g["linregress_slope_se"]);
    EXPECT_FALSE(f.weighted);
  }
}

TEST(LeastSquares, ThesisSlopesInterceptsAndR2) {
  // SPEC.md: slopes 4.026559 / 4.673127, intercepts −4791.070 / −5511.436, R² 0.998395 / 0.999039
  const auto& g4 = golden()["thesis_motor4_mN"];
  const auto& g2 = golden()["thesis_motor2_mN"];
  const LineFit f4 = fit_line_ols(vec(g4["x"]), vec(g4["y"]));
  const LineFit f2 = fit_line_ols(vec(g2["x"]), vec(g2["y"]));
  EXPECT_NEAR(f4.slope, 4.026559, 5e-7);
  EXPECT_NEAR(f2.slope, 4.673127, 5e-7);
  EXPECT_NEAR(f4.intercept, -4791.070, 5e-4);
  EXPECT_NEAR(f2.intercept, -5511.436, 5e-4);
  EXPECT_NEAR(f4.r2, 0.998395, 5e-7);
  EXPECT_NEAR(f2.r2, 0.999039, 5e-7);
}

TEST(LeastSquares, WlsIsEq238WithUnscaledCovariance) {
  const auto& g = golden()["wls_motor2_sigma"];
  const LineFit f = fit_line_wls(vec(g["x"]), vec(g["y"]), vec(g["sigma"]));
  expect_fit(f, g);
  expect_rel(f.slope_se, g["eq238_slope_se"]);
  expect_rel(f.intercept_se, g["eq238_intercept_se"]);
  expect_rel(f.chi2, g["chi2"]);
  EXPECT_TRUE(f.weighted);
  // Not rescaled: multiplying every σ by 10 multiplies the standard errors by 10 and leaves the
  // line unchanged (a rescaled covariance would not change).
  const LineFit f10 = fit_line_wls(vec(g["x"]), vec(g["y"]), 10.0 * vec(g["sigma"]));
  expect_rel(f10.slope, f.slope);
  expect_rel(f10.slope_se, 10.0 * f.slope_se);
}

TEST(LeastSquares, ExactLineAndTwoPoints) {
  Vector x(3), y(3);
  x << 1, 2, 3;
  y << 3, 5, 7;  // y = 2x + 1 exactly
  const LineFit f = fit_line_ols(x, y);
  EXPECT_NEAR(f.slope, 2.0, 1e-14);
  EXPECT_NEAR(f.intercept, 1.0, 1e-14);
  EXPECT_NEAR(f.r2, 1.0, 1e-15);
  EXPECT_NEAR(f.slope_se, 0.0, 1e-12);
  const LineFit two = fit_line_ols(x.head(2), y.head(2));
  EXPECT_NEAR(two.slope, 2.0, 1e-14);
  EXPECT_TRUE(std::isnan(two.slope_se));  // no degrees of freedom left
}

TEST(LeastSquares, BadInputs) {
  Vector one(1), x(3), y(3), s(3);
  one << 1;
  x << 5, 5, 5;
  y << 1, 2, 3;
  s << 1, 0, 1;
  EXPECT_THROW(fit_line_ols(one, one), InputError);
  EXPECT_THROW(fit_line_ols(x, y), InputError);
  EXPECT_THROW(fit_line_ols(x, y.head(2)), InputError);
  Vector x2(3);
  x2 << 1, 2, 3;
  EXPECT_THROW(fit_line_wls(x2, y, s), InputError);
  try {
    fit_line_ols(x, y);
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "all x values are equal (the slope is undetermined)");
  }
}

TEST(ThrustCurve, ThesisTablesInMilliNewtonConvertToNewton) {
  const auto& g = golden()["thesis_motor4_mN"];
  const ThrustCurve c = fit_thrust_curve(vec(g["x"]), vec(g["y"]), std::nullopt,
                                         {ThrustUnit::kMilliNewton, Grouping::kAuto});
  EXPECT_EQ(c.method, "ols");
  expect_rel(c.fit.slope, g["slope"].get<double>() * 1e-3);  // N/µs
  expect_rel(c.fit.intercept, g["intercept"].get<double>() * 1e-3);
  EXPECT_NEAR(c.thrust_N(1300.0), (4.026559090909073 * 1300 - 4791.0702272727) * 1e-3, 1e-9);
}

TEST(ThrustCurve, RepeatedSignalsAreGroupedAndWeighted) {
  const auto& g = golden()["grouped_motor4_mN"];
  const ThrustCurve c = fit_thrust_curve(vec(g["rows_x"]), vec(g["rows_y"]), std::nullopt,
                                         {ThrustUnit::kNewton, Grouping::kAuto});
  EXPECT_EQ(c.method, "wls-grouped");
  ASSERT_EQ(c.groups.size(), 11u);
  EXPECT_EQ(c.groups[0].count, 30u);
  const Vector gs = vec(g["sigma"]), gm = vec(g["y"]);
  for (std::size_t i = 0; i < 11; ++i) {
    EXPECT_NEAR(c.groups[i].mean_N, gm(static_cast<Eigen::Index>(i)), 1e-9);
    EXPECT_NEAR(c.groups[i].sigma_N, gs(static_cast<Eigen::Index>(i)), 1e-9);
  }
  expect_fit(c.fit, g);
  const ThrustCurve raw = fit_thrust_curve(vec(g["rows_x"]), vec(g["rows_y"]), std::nullopt,
                                           {ThrustUnit::kNewton, Grouping::kNone});
  EXPECT_EQ(raw.method, "ols");
}

TEST(ThrustCurve, UnitsAndBadInputs) {
  EXPECT_DOUBLE_EQ(newtons_per(parse_thrust_unit("gf")), 9.80665e-3);
  EXPECT_DOUBLE_EQ(newtons_per(parse_thrust_unit("mN")), 1e-3);
  EXPECT_THROW(parse_thrust_unit("lbf"), InputError);
  Vector x(3), y(3);
  x << 1300, 1300, 1300;
  y << 1, 2, 3;
  try {
    fit_thrust_curve(x, y, std::nullopt);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("all 3 signals are equal"), std::string::npos);
  }
  Vector x1(1), y1(1);
  x1 << 1300;
  y1 << 1;
  EXPECT_THROW(fit_thrust_curve(x1, y1, std::nullopt), InputError);
  // a group with one sample, a group with zero spread
  Vector xs(3), ys(3);
  xs << 1300, 1300, 1310;
  ys << 1, 2, 3;
  EXPECT_THROW(fit_thrust_curve(xs, ys, std::nullopt), InputError);
  Vector xz(4), yz(4);
  xz << 1300, 1300, 1310, 1310;
  yz << 1, 1, 3, 4;
  EXPECT_THROW(fit_thrust_curve(xz, yz, std::nullopt), InputError);
}

TEST(Inertia, Eq229ThesisValue) {
  const auto& g = golden()["inertia"];
  const double J = sphere_and_point_masses_inertia({g["m"], g["R"], g["M"], g["l"]});
  EXPECT_NEAR(J, g["Jx"].get<double>(), 1e-15);
  EXPECT_NEAR(J, 0.01368508, 5e-9);
  EXPECT_THROW(sphere_and_point_masses_inertia({-0.352, 0.235, 0.067, 0.21}), InputError);
  EXPECT_THROW(sphere_and_point_masses_inertia({0, 0, 0, 0}), InputError);
}

}  // namespace
}  // namespace quadlab::ident
