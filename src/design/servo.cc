#include "quadlab/design/servo.h"

#include <fmt/format.h>

#include "quadlab/core/error.h"

namespace quadlab::design {

Type1Servo type1_servo(const lti::StateSpace& plant, const Eigen::Ref<const Matrix>& K) {
  const auto n = plant.nx(), m = plant.nu(), p = plant.ny();
  require_shape(K, m, n, "K");
  require_finite(K, "K");
  if (plant.D().norm() != 0.0) throw InputError("type-1 servo: the plant must have D = 0");
  if (plant.is_discrete()) throw InputError("type-1 servo: the plant must be continuous (Ts = 0)");
  // [A; C] N_x = [0; I], solved in the least-squares sense and checked to be exact.
  Matrix M(n + p, n);
  M << plant.A(), plant.C();
  Matrix rhs = Matrix::Zero(n + p, p);
  rhs.bottomRows(p).setIdentity();
  const Matrix Nx = M.completeOrthogonalDecomposition().solve(rhs);
  const double resid = (M * Nx - rhs).norm();
  if (!(resid <= 1e-9 * std::max(1.0, M.norm() * Nx.norm()))) {
    throw InputError(
        "type-1 servo: the plant has no integrator that holds y = r with u = 0 (no N_x with "
        "A·N_x = 0, C·N_x = I); use the integral servo");
  }
  Matrix Kr = K * Nx;
  Matrix Acl = plant.A() - plant.B() * K;
  Matrix Bcl = plant.B() * Kr;
  return Type1Servo{Matrix(K), Kr, Nx,
                    lti::StateSpace(Acl, Bcl, plant.C(), Matrix::Zero(p, p), 0.0)};
}

lti::StateSpace integral_augmentation(const lti::StateSpace& plant) {
  const auto n = plant.nx(), m = plant.nu(), p = plant.ny();
  Matrix A = Matrix::Zero(n + p, n + p);
  Matrix B = Matrix::Zero(n + p, m);
  const double h = plant.is_discrete() ? plant.Ts() : 1.0;
  A.topLeftCorner(n, n) = plant.A();
  A.bottomLeftCorner(p, n) = -h * plant.C();
  if (plant.is_discrete()) A.bottomRightCorner(p, p).setIdentity();
  B.topRows(n) = plant.B();
  B.bottomRows(p) = -h * plant.D();
  Matrix C = Matrix::Zero(p, n + p);
  C.leftCols(n) = plant.C();
  return lti::StateSpace(A, B, C, plant.D(), plant.Ts());
}

lti::StateSpace integral_closed_loop(const lti::StateSpace& plant,
                                     const Eigen::Ref<const Matrix>& Kx,
                                     const Eigen::Ref<const Matrix>& Ki) {
  const auto n = plant.nx(), m = plant.nu(), p = plant.ny();
  require_shape(Kx, m, n, "Kx");
  require_shape(Ki, m, p, "Ki");
  const lti::StateSpace aug = integral_augmentation(plant);
  Matrix K(m, n + p);
  K << Kx, Ki;
  const Matrix Acl = aug.A() - aug.B() * K;
  Matrix Br = Matrix::Zero(n + p, p);
  Br.bottomRows(p).setIdentity();
  if (plant.is_discrete()) Br *= plant.Ts();
  const Matrix Ccl = aug.C() - plant.D() * K;
  return lti::StateSpace(Acl, Br, Ccl, Matrix::Zero(p, p), plant.Ts());
}

IntegralServo integral_servo(const lti::StateSpace& plant, const ComplexVector& poles,
                             const PlaceOptions& options) {
  const auto n = plant.nx(), p = plant.ny();
  const lti::StateSpace aug = integral_augmentation(plant);
  if (poles.size() != n + p) {
    throw InputError(fmt::format(
        "integral servo: expected {} poles ({} states + {} integrators) but got {}", n + p, n, p,
        poles.size()));
  }
  IntegralServo s{Matrix(), Matrix(), Matrix(), place(aug.A(), aug.B(), poles, options),
                  lti::StateSpace(Matrix::Zero(1, 1), Matrix::Zero(1, 1), Matrix::Zero(1, 1),
                                  Matrix::Zero(1, 1))};
  s.K = s.placement.K;
  s.Kx = s.K.leftCols(n);
  s.Ki = s.K.rightCols(p);
  s.closed_loop = integral_closed_loop(plant, s.Kx, s.Ki);
  return s;
}

}  // namespace quadlab::design
