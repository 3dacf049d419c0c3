#include "quadlab/lti/state_space.h"

#include <fmt/format.h>

#include <cmath>

#include "quadlab/core/error.h"

namespace quadlab::lti {

StateSpace::StateSpace(Matrix A, Matrix B, Matrix C, Matrix D, double Ts)
    : A_(std::move(A)), B_(std::move(B)), C_(std::move(C)), D_(std::move(D)), Ts_(Ts) {
  if (A_.rows() != A_.cols()) {
    throw InputError(fmt::format("A must be square but is {}x{}", A_.rows(), A_.cols()));
  }
  const auto nx = A_.rows();
  if (B_.rows() != nx) {
    throw InputError(fmt::format("B has {} rows but A has {}", B_.rows(), nx));
  }
  if (C_.cols() != nx) {
    throw InputError(fmt::format("C has {} columns but A has {} rows", C_.cols(), nx));
  }
  if (D_.rows() != C_.rows()) {
    throw InputError(fmt::format("D has {} rows but C has {}", D_.rows(), C_.rows()));
  }
  if (D_.cols() != B_.cols()) {
    throw InputError(fmt::format("D has {} columns but B has {}", D_.cols(), B_.cols()));
  }
  if (B_.cols() == 0) throw InputError("the system has no inputs (B and D have 0 columns)");
  if (C_.rows() == 0) throw InputError("the system has no outputs (C and D have 0 rows)");
  require_finite(A_, "A");
  require_finite(B_, "B");
  require_finite(C_, "C");
  require_finite(D_, "D");
  if (!std::isfinite(Ts_) || Ts_ < 0.0) {
    throw InputError(fmt::format(
        "Ts is {} (the sample time must be a positive number of seconds, or 0 for continuous)",
        Ts_));
  }
}

StateSpace StateSpace::full_state(Matrix A, Matrix B, double Ts) {
  const auto nx = A.rows();
  const auto nu = B.cols();
  return StateSpace(std::move(A), std::move(B), Matrix::Identity(nx, nx), Matrix::Zero(nx, nu),
                    Ts);
}

}  // namespace quadlab::lti
