/// \file
/// Thrust-stand identification: the affine curve thrust = slope·signal + intercept of one motor
/// (thesis 000, section 4.1: 11 signal levels × 30 samples, Quadros 5 and 6, slopes k′ and k″).
///
/// Units: the signal is a PWM pulse width in µs; thrust is converted to newtons at this edge from
/// the unit the data was recorded in (the thesis's tables are labelled N but are grams × 9.81,
/// i.e. mN). The result is always N and N/µs.
#pragma once

#include <optional>
#include <string>

#include "quadlab/core/types.h"
#include "quadlab/ident/least_squares.h"

namespace quadlab::ident {

/// Unit in which thrust (and σ) values were recorded; converted to N by fit_thrust_curve.
enum class ThrustUnit {
  kNewton,      ///< N
  kMilliNewton, ///< mN (the thesis's tables)
  kGram,        ///< a scale reading in grams, converted with standard gravity 9.80665 m/s²
  kGramForce,   ///< gf, the same conversion as kGram
};

/// Newtons per one unit of `u`.
double newtons_per(ThrustUnit u);
/// Parses "N", "mN", "g", "gf"; throws InputError listing the accepted names.
ThrustUnit parse_thrust_unit(const std::string& name);
/// The name parse_thrust_unit accepts for `u`: "N", "mN", "g" or "gf" (static storage).
const char* to_string(ThrustUnit u);

/// How repeated signals are treated when no σ column is given.
enum class Grouping {
  kAuto,  ///< group when some signal value repeats, otherwise OLS on the points
  kNone,  ///< never group: OLS on every row
};

/// Options of fit_thrust_curve.
struct ThrustCurveOptions {
  ThrustUnit unit = ThrustUnit::kNewton;  ///< unit of the thrust (and σ) values given
  Grouping grouping = Grouping::kAuto;    ///< whether rows with a repeated signal are grouped (no σ)
};

/// One group of rows with the same signal.
struct ThrustGroup {
  double signal_us = 0.0;  ///< the PWM pulse width shared by the group's rows [µs]
  double mean_N = 0.0;     ///< mean thrust of the group's rows, converted to N
  double sigma_N = 0.0;  ///< σ of the mean: sample (n − 1) standard deviation / √count [N]
  std::size_t count = 0;   ///< number of input rows in the group (≥ 2)
};

/// Result of fit_thrust_curve: the line thrust [N] = slope [N/µs] · signal [µs] + intercept [N]
/// and how it was obtained.
struct ThrustCurve {
  /// The line in SI: slope [N/µs], intercept [N]; residuals [N] per fitted point (group or row).
  LineFit fit;
  /// "ols" (no σ, no repeats), "wls" (σ column given), "wls-grouped" (repeats grouped).
  std::string method;
  std::vector<ThrustGroup> groups;  ///< filled for "wls-grouped"
  std::size_t rows = 0;             ///< number of input rows
  /// Thrust [N] at signal `signal_us`.
  double thrust_N(double signal_us) const { return fit.slope * signal_us + fit.intercept; }
};

/// Fits the thrust curve of one motor.
///  * `sigma` given (same length as `thrust`, same unit): weighted LS on the rows (eq. 2.38).
///  * otherwise, if some signal repeats and grouping is kAuto: rows with the same signal are
///    grouped (mean thrust, σ = sd/√n with the n − 1 sample standard deviation), then weighted
///    LS on the group means. Every group needs ≥ 2 rows and a non-zero spread.
///  * otherwise ordinary least squares.
/// Throws InputError for fewer than 2 points (or 2 distinct signals), all-equal signals, lengths
/// that differ, a non-positive σ, a group with a single row or zero spread, non-finite values.
ThrustCurve fit_thrust_curve(const Eigen::Ref<const Vector>& signal_us,
                             const Eigen::Ref<const Vector>& thrust,
                             const std::optional<Vector>& sigma,
                             const ThrustCurveOptions& options = {});

}  // namespace quadlab::ident
