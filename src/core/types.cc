#include "quadlab/core/types.h"

#include <fmt/format.h>

#include "quadlab/core/error.h"

namespace quadlab {

void require_finite(const Eigen::Ref<const Matrix>& m, const std::string& what) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (!std::isfinite(m(i, j))) {
        throw InputError(fmt::format("{}[{}][{}] is {} (entries must be finite numbers)", what, i,
                                     j, m(i, j)));
      }
    }
  }
}

void require_shape(const Eigen::Ref<const Matrix>& m, Eigen::Index rows, Eigen::Index cols,
                   const std::string& what) {
  if (m.rows() != rows || m.cols() != cols) {
    throw InputError(
        fmt::format("{} must be {}x{} but is {}x{}", what, rows, cols, m.rows(), m.cols()));
  }
}

}  // namespace quadlab
