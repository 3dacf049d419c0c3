/// \file
/// Straight-line least squares: y = slope·x + intercept, ordinary and weighted.
///
/// Thesis 000, section 2.3, eq. 2.38: with per-point standard deviations σᵢ the weighted estimate is
/// ~~~
///   [ã; b̃] = [Σ1/σᵢ², Σxᵢ/σᵢ²; Σxᵢ/σᵢ², Σxᵢ²/σᵢ²]⁻¹ [Σyᵢ/σᵢ²; Σxᵢyᵢ/σᵢ²]
/// ~~~
/// (ã the intercept, b̃ the slope) and its covariance is that same inverse (XᵀWX)⁻¹, W = diag(1/σᵢ²),
/// NOT rescaled by the residual variance: the σᵢ are taken as known (Helene 2006).
/// Without σ, ordinary least squares with the usual standard errors: cov = s²·(XᵀX)⁻¹,
/// s² = Σrᵢ²/(n − 2) — numpy.polyfit(x, y, 1, cov='unscaled') times s², scipy.stats.linregress.
///
/// Both are computed about the (weighted) mean of x, which gives the same numbers as the normal
/// equations above without their ill-conditioning when x is far from 0 (PWM signals ≈ 1300 µs).
#pragma once

#include "quadlab/core/types.h"

namespace quadlab::ident {

/// Result of a straight-line fit y = slope·x + intercept (fit_line_ols, fit_line_wls). Standard
/// errors and covariance are in the units of the coefficients; see the file comment for how they
/// are defined for OLS and WLS.
struct LineFit {
  double slope = 0.0;         ///< [y units per x unit]
  double intercept = 0.0;     ///< [y units]
  double slope_se = 0.0;      ///< standard error of the slope; NaN for OLS with n = 2
  double intercept_se = 0.0;  ///< standard error of the intercept; NaN for OLS with n = 2
  double covariance = 0.0;    ///< cov(slope, intercept)
  /// Coefficient of determination 1 − SSR/SST; for WLS both sums are weighted by 1/σᵢ² and SST is
  /// taken about the weighted mean of y.
  double r2 = 0.0;
  /// Σ (rᵢ/σᵢ)² for WLS (χ², n − 2 degrees of freedom); Σ rᵢ² for OLS.
  double chi2 = 0.0;
  Vector residuals;  ///< yᵢ − (slope·xᵢ + intercept), in y units, same order as the input
  std::size_t n = 0;  ///< number of points
  bool weighted = false;  ///< true when produced by fit_line_wls (σᵢ given), false for OLS
};

/// Ordinary least squares line through (x, y). x and y have the same length n ≥ 2 and finite
/// entries. Throws InputError "needs at least 2 points", "x and y have different lengths",
/// "all x values are equal (the slope is undetermined)".
LineFit fit_line_ols(const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& y);

/// Weighted least squares line, eq. 2.38, weights 1/σᵢ², covariance (XᵀWX)⁻¹ not rescaled.
/// Throws InputError as fit_line_ols and "sigma must be positive" (naming the index).
LineFit fit_line_wls(const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& y,
                     const Eigen::Ref<const Vector>& sigma);

}  // namespace quadlab::ident
