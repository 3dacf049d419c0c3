#include "quadlab/ident/least_squares.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "quadlab/core/error.h"

namespace quadlab::ident {
namespace {

void check_inputs(const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& y) {
  if (x.size() != y.size()) {
    throw InputError(fmt::format("x and y have different lengths ({} and {})", x.size(), y.size()));
  }
  if (x.size() < 2) {
    throw InputError(fmt::format("a line fit needs at least 2 points, got {}", x.size()));
  }
  require_finite(x, "x");
  require_finite(y, "y");
}

// Weighted fit about the weighted mean x̄ (w = 1 for OLS). Returns the fit with unscaled
// covariance (XᵀWX)⁻¹ in se/covariance fields.
LineFit weighted_core(const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& y,
                      const Vector& w) {
  const double sw = w.sum();
  const double xm = w.dot(x) / sw;
  const double ym = w.dot(y) / sw;
  const Vector dx = x.array() - xm;
  const Vector dy = y.array() - ym;
  const double sxx = (w.array() * dx.array().square()).sum();
  // Spread relative to the scale of x: all-equal signals make sxx zero (or rounding noise).
  const double scale = std::max(1.0, x.cwiseAbs().maxCoeff());
  if (!(sxx > 1e-24 * scale * scale * sw)) {
    throw InputError("all x values are equal (the slope is undetermined)");
  }
  const double sxy = (w.array() * dx.array() * dy.array()).sum();
  LineFit f;
  f.n = static_cast<std::size_t>(x.size());
  f.slope = sxy / sxx;
  f.intercept = ym - f.slope * xm;
  f.residuals = y.array() - (f.slope * x.array() + f.intercept);
  // (XᵀWX)⁻¹ with X = [x 1], written about x̄:
  //   var(b) = 1/Sxx, var(a) = 1/Σw + x̄²/Sxx, cov(a, b) = −x̄/Sxx.
  const double var_b = 1.0 / sxx;
  const double var_a = 1.0 / sw + xm * xm / sxx;
  f.slope_se = var_b;       // variances for now; callers scale and take roots
  f.intercept_se = var_a;
  f.covariance = -xm / sxx;
  const double ssr = (w.array() * f.residuals.array().square()).sum();
  const double sst = (w.array() * dy.array().square()).sum();
  f.chi2 = ssr;
  f.r2 = sst > 0.0 ? 1.0 - ssr / sst : 1.0;
  return f;
}

}  // namespace

LineFit fit_line_ols(const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& y) {
  check_inputs(x, y);
  LineFit f = weighted_core(x, y, Vector::Ones(x.size()));
  const auto dof = static_cast<double>(x.size()) - 2.0;
  const double s2 = dof > 0 ? f.chi2 / dof : std::numeric_limits<double>::quiet_NaN();
  f.slope_se = std::sqrt(s2 * f.slope_se);
  f.intercept_se = std::sqrt(s2 * f.intercept_se);
  f.covariance *= s2;
  f.weighted = false;
  return f;
}

LineFit fit_line_wls(const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& y,
                     const Eigen::Ref<const Vector>& sigma) {
  check_inputs(x, y);
  if (sigma.size() != x.size()) {
    throw InputError(fmt::format("sigma has {} entries but there are {} points", sigma.size(),
                                 x.size()));
  }
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (!(sigma(i) > 0.0) || !std::isfinite(sigma(i))) {
      throw InputError(fmt::format("sigma must be positive and finite, but point {} has {}",
                                   i + 1, sigma(i)));
    }
  }
  const Vector w = sigma.array().square().inverse();
  LineFit f = weighted_core(x, y, w);
  f.slope_se = std::sqrt(f.slope_se);
  f.intercept_se = std::sqrt(f.intercept_se);
  f.weighted = true;
  return f;
}

}  // namespace quadlab::ident
