#include "quadlab/design/bryson.h"

#include <fmt/format.h>

#include <cmath>

#include "quadlab/core/error.h"

namespace quadlab::design {
namespace {

Matrix weights(const Eigen::Ref<const Vector>& maxima, const char* what) {
  const auto n = maxima.size();
  Matrix W = Matrix::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = maxima(i);
    if (std::isnan(x) || !(x > 0.0)) {
      throw InputError(fmt::format(
          "{}[{}] = {}: a Bryson maximum must be positive (or Inf for no weight)", what, i, x));
    }
    W(i, i) = std::isinf(x) ? 0.0 : 1.0 / (x * x);
  }
  return W;
}

}  // namespace

BrysonWeights bryson(const Eigen::Ref<const Vector>& max_states,
                     const Eigen::Ref<const Vector>& max_inputs) {
  if (max_inputs.size() == 0) throw InputError("max-inputs is empty: at least one input is needed");
  BrysonWeights w{weights(max_states, "max_states"), weights(max_inputs, "max_inputs")};
  for (Eigen::Index j = 0; j < w.R.rows(); ++j) {
    if (w.R(j, j) == 0.0) {
      throw InputError(fmt::format(
          "max_inputs[{}] is infinite: R must be positive definite, every input needs a finite "
          "maximum",
          j));
    }
  }
  return w;
}

}  // namespace quadlab::design
