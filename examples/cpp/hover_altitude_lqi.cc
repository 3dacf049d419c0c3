// Example: linearize the 6-DOF quadrotor (thesis 001) at hover and design the altitude loop, an
// LQR with integral action whose weights come from Bryson's rule (the thesis script's maxima).
//
//   nonlinear model eq. 2.33 → exact hover Jacobians (automatic differentiation) → altitude
//   subsystem [z, vz] with input U1 → LQI on [z, vz, ∫(r − z)] → K = [−45.437555, −10.322856, 100].
#include <cmath>
#include <cstdio>

#include "quadlab/design/bryson.h"
#include "quadlab/design/lqi.h"
#include "quadlab/models/linearize.h"

int main() {
  using namespace quadlab;
  const models::QuadrotorParams vehicle;  // Table 4.1 with the script's Iyy
  const models::Linearization lin = models::linearize_hover(vehicle);
  std::printf("equilibrium_residual %.3g controllability_rank %ld\n", lin.equilibrium_residual,
              static_cast<long>(lin.controllability_rank));

  // Cut the altitude channel out of the 12-state model: states z, vz; input U1; output z.
  const int idx[2] = {models::kZ, models::kVz};
  Matrix A(2, 2), B(2, 1);
  for (int i = 0; i < 2; ++i) {
    B(i, 0) = lin.B(idx[i], models::kU1);
    for (int j = 0; j < 2; ++j) A(i, j) = lin.A(idx[i], idx[j]);
  }
  const lti::StateSpace altitude(A, B, Matrix{{1.0, 0.0}}, Matrix::Zero(1, 1));

  // Bryson: z within 1000 m, vz within 10 km/h, the integral within 0.1 m·s; U1 within 10 N.
  const design::BrysonWeights w = design::bryson(Vector{{1000.0, 10.0 / 3.6, 0.1}}, Vector{{10.0}});
  const design::LqiResult r = design::lqi(altitude, w.Q, w.R);

  std::printf("K %.10g %.10g %.10g\n", r.K(0, 0), r.K(0, 1), r.K(0, 2));
  for (Eigen::Index i = 0; i < r.lqr.poles.size(); ++i)
    std::printf("pole %.10g %.10g\n", r.lqr.poles[i].real(), r.lqr.poles[i].imag());
  std::printf("residual %.3g warnings %zu\n", r.lqr.residual, r.lqr.warnings.size());
  return 0;
}
