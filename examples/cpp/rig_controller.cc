// Example: design the 1-DOF rig's controller (thesis 000) from its time-domain specifications.
//
//   specs (settling 0.3 s, 1 % overshoot) → desired poles → pole placement with the two
//   redundant motor inputs (rank-1 B) → K, printed; then the closed loop's step metrics.
//
// Build: part of the project (examples/cpp/CMakeLists.txt). Run: build/<dir>/examples/cpp/rig_controller
#include <cstdio>

#include "quadlab/design/pole_placement.h"
#include "quadlab/design/specs.h"
#include "quadlab/lti/analysis.h"
#include "quadlab/lti/step_info.h"
#include "quadlab/models/rig_1dof.h"

int main() {
  using namespace quadlab;
  // The rig as the thesis identified it: slopes of the two thrust curves [N/µs] (the thesis's
  // tables are mN: 4.026559 and 4.673127 mN/µs), arm l, inertia Jx = 2/5·m·R² + 2·l²·M.
  models::Rig1DofParameters rig;
  rig.inertia_kg_m2 = 2.0 / 5.0 * 0.352 * 0.235 * 0.235 + 2.0 * 0.21 * 0.21 * 0.067;
  rig.arm_length_m = 0.21;
  rig.motor4.slope_N_per_us = 4.026559e-3;
  rig.motor2.slope_N_per_us = 4.673127e-3;
  // Eq. 3.8 as published (states in degrees, B = l·k[mN/µs]/Jx): A = [0 1; 0 0], B = [0 0; 61.79 −71.71].
  const lti::StateSpace plant = models::rig_linear_model(rig, models::Rig1DofVariant::kAsPublished);

  const design::SpecsResult specs = design::poles_from_specs(/*settling_time_s=*/0.3, /*overshoot_pct=*/1.0);
  const design::PlaceResult placed = design::place(plant.A(), plant.B(), specs.poles);

  std::printf("zeta %.10g wn %.10g\n", specs.zeta, specs.wn_rad_s);
  std::printf("B %.10g %.10g\n", plant.B()(1, 0), plant.B()(1, 1));
  std::printf("rank_B %ld\n", static_cast<long>(placed.rank_B));
  std::printf("K %.10g %.10g %.10g %.10g\n", placed.K(0, 0), placed.K(0, 1), placed.K(1, 0), placed.K(1, 1));
  for (Eigen::Index i = 0; i < placed.poles.size(); ++i)
    std::printf("pole %.10g %.10g\n", placed.poles[i].real(), placed.poles[i].imag());

  // Type-1 servo as the thesis builds it: reference into B·[K11; K21], angle output.
  const Matrix Acl = plant.A() - plant.B() * placed.K;
  const Matrix Bcl = plant.B() * placed.K.col(0);
  const lti::StateSpace loop(Acl, Bcl, plant.C(), Matrix::Zero(1, 1));
  const lti::StepInfo info = lti::step_info(loop);
  std::printf("settling_time_s %.10g overshoot_percent %.10g\n", *info.settling_time_s, *info.overshoot_percent);
  return 0;
}
