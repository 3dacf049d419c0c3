#include "quadlab/lti/fit.h"

#include <fmt/format.h>

#include <cmath>

#include "quadlab/core/error.h"

namespace quadlab::lti {

FitMetrics fit_metrics(const Eigen::Ref<const Vector>& measured,
                       const Eigen::Ref<const Vector>& model) {
  if (measured.size() == 0) throw InputError("the measured series is empty");
  if (model.size() != measured.size()) {
    throw InputError(fmt::format("the model has {} samples but the measured series has {}",
                                 model.size(), measured.size()));
  }
  require_finite(measured, "measured");
  require_finite(model, "model");
  FitMetrics f;
  f.samples = measured.size();
  const Vector e = measured - model;
  const double n = static_cast<double>(measured.size());
  f.mae = e.cwiseAbs().sum() / n;
  f.rmse = std::sqrt(e.squaredNorm() / n);
  const double spread = (measured.array() - measured.mean()).matrix().norm();
  if (spread > 0.0) {
    f.fit_percent = 100.0 * (1.0 - e.norm() / spread);
  } else {
    f.note = "the measured series is constant, so the NRMSE fit (relative to its spread) is undefined";
  }
  const double mean_abs = measured.cwiseAbs().sum() / n;
  if (mean_abs > 0.0) f.mae_percent_of_mean_abs = 100.0 * f.mae / mean_abs;
  return f;
}

}  // namespace quadlab::lti
