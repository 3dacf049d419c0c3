#include "quadlab/design/lqi.h"

#include <fmt/format.h>

#include "quadlab/core/error.h"
#include "quadlab/design/servo.h"
#include "quadlab/lti/c2d.h"

namespace quadlab::design {
namespace {

void check_weights(const lti::StateSpace& plant, const Eigen::Ref<const Matrix>& Q,
                   const Eigen::Ref<const Matrix>& R) {
  const auto na = plant.nx() + plant.ny();
  if (Q.rows() != na || Q.cols() != na) {
    throw InputError(fmt::format(
        "Q must be {}x{} (the {} states followed by the {} integrators) but is {}x{}", na, na,
        plant.nx(), plant.ny(), Q.rows(), Q.cols()));
  }
  require_shape(R, plant.nu(), plant.nu(), "R");
}

LqiResult split(LqrResult r, const lti::StateSpace& aug, Eigen::Index n, Eigen::Index p) {
  LqiResult out{r.K, r.K.leftCols(n), r.K.rightCols(p), std::move(r), aug};
  return out;
}

}  // namespace

DiscreteCost discretize_cost(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                             const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                             const Eigen::Ref<const Matrix>& N, double Ts) {
  const auto n = A.rows(), m = B.cols();
  if (!(Ts > 0.0) || !std::isfinite(Ts)) throw InputError("Ts must be a positive number of seconds");
  const auto k = n + m;
  Matrix F = Matrix::Zero(k, k);
  F.topLeftCorner(n, n) = A;
  F.topRightCorner(n, m) = B;
  Matrix W(k, k);
  W.topLeftCorner(n, n) = Q;
  W.bottomRightCorner(m, m) = R;
  if (N.size()) {
    W.topRightCorner(n, m) = N;
    W.bottomLeftCorner(m, n) = N.transpose();
  } else {
    W.topRightCorner(n, m).setZero();
    W.bottomLeftCorner(m, n).setZero();
  }
  Matrix M = Matrix::Zero(2 * k, 2 * k);
  M.topLeftCorner(k, k) = -F.transpose();
  M.topRightCorner(k, k) = W;
  M.bottomRightCorner(k, k) = F;
  const Matrix E = lti::expm(M * Ts);
  const Matrix Phi = E.bottomRightCorner(k, k);
  Matrix Wd = Phi.transpose() * E.topRightCorner(k, k);
  Wd = (0.5 * (Wd + Wd.transpose())).eval();
  return DiscreteCost{Wd.topLeftCorner(n, n), Wd.bottomRightCorner(m, m), Wd.topRightCorner(n, m)};
}

LqiResult lqi(const lti::StateSpace& plant, const Eigen::Ref<const Matrix>& Q,
              const Eigen::Ref<const Matrix>& R, const LqrOptions& options) {
  check_weights(plant, Q, R);
  const lti::StateSpace aug = integral_augmentation(plant);
  LqrResult r = plant.is_discrete()
                    ? dlqr(aug.A(), aug.B(), Q, R, Matrix(0, 0), options)
                    : lqr(aug.A(), aug.B(), Q, R, Matrix(0, 0), options);
  return split(std::move(r), aug, plant.nx(), plant.ny());
}

LqiResult lqi_sampled(const lti::StateSpace& plant, double Ts, const Eigen::Ref<const Matrix>& Q,
                      const Eigen::Ref<const Matrix>& R, const LqrOptions& options) {
  if (plant.is_discrete()) {
    throw InputError("lqi_sampled needs a continuous plant (Ts = 0); use lqi for a discrete one");
  }
  check_weights(plant, Q, R);
  const lti::StateSpace aug = integral_augmentation(plant);
  const lti::StateSpace augd = lti::c2d(aug, Ts, lti::Discretization::kZoh);
  const DiscreteCost c = discretize_cost(aug.A(), aug.B(), Q, R, Matrix(0, 0), Ts);
  LqrResult r = dlqr(augd.A(), augd.B(), c.Q, c.R, c.N, options);
  return split(std::move(r), augd, plant.nx(), plant.ny());
}

}  // namespace quadlab::design
