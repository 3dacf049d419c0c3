/// \file
/// Goodness of fit between a measured output y and a modelled output ŷ (same samples).
#pragma once

#include <optional>
#include <string>

#include "quadlab/core/types.h"

namespace quadlab::lti {

/// Goodness of fit of a modelled output to a measured one (fit_metrics), in the units of y.
struct FitMetrics {
  /// NRMSE fit as MATLAB's compare: 100·(1 − ‖y − ŷ‖₂ / ‖y − mean(y)‖₂) [%]. 100 is a perfect
  /// fit, 0 is no better than the mean, negative is worse. nullopt when y is constant (the
  /// denominator is 0), with `note` saying so.
  std::optional<double> fit_percent;
  double mae = 0.0;   ///< mean |y − ŷ| (units of y)
  double rmse = 0.0;  ///< √(mean (y − ŷ)²) (units of y)
  /// Thesis 000's script metric: 100·MAE / mean|y| [%]; nullopt when y is identically 0.
  std::optional<double> mae_percent_of_mean_abs;
  Eigen::Index samples = 0;  ///< number of samples N compared
  /// Why a metric is missing (e.g. a constant measured series makes fit_percent undefined);
  /// empty when every metric is present.
  std::string note;
};

/// Fit of `model` to `measured` (both N ≥ 1 samples). Throws InputError on a size mismatch, an
/// empty series or non-finite values (naming "measured"/"model").
FitMetrics fit_metrics(const Eigen::Ref<const Vector>& measured,
                       const Eigen::Ref<const Vector>& model);

}  // namespace quadlab::lti
