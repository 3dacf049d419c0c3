// The plain, straightforward implementation of the issue-8 workload (sim/hover_lqi_loop.h): the
// model through quadrotor_derivative (its own sin/cos at every call), the reference's sin/cos at
// every stage, the dense 4×16 gain, the generic rk4_step. It is the reference the fast engine is
// tested against (sim/hover_lqi_loop_test.cc) and the baseline of bench/sim6dof_bench.cc.
#pragma once

#include <cmath>

#include "quadlab/models/quadrotor_6dof.h"
#include "quadlab/sim/hover_lqi_loop.h"
#include "quadlab/sim/integrators.h"

namespace quadlab::sim {

/// Runs `steps` steps of the workload from s0 at step index first_step with the plain method.
inline LoopState simulate_hover_lqi_plain(const HoverLqiWorkload& w, const LoopState& s0, long first_step,
                                          long steps) {
  using models::State6;
  const auto& P = w.params;
  LoopState s = s0;
  for (long k = first_step; k < first_step + steps; ++k) {
    const double t = static_cast<double>(k) * w.dt_s;
    LoopState s_ref = LoopState::Zero();
    s_ref[models::kX] = std::sin(0.1 * t);
    s_ref[models::kY] = std::cos(0.1 * t);
    s_ref[models::kZ] = -0.3 * t;
    s_ref[models::kVx] = 0.1 * std::cos(0.1 * t);
    s_ref[models::kVy] = -0.1 * std::sin(0.1 * t);
    s_ref[models::kVz] = -0.3;
    const models::Input6 u = models::Input6(P.hover_thrust_N(), 0, 0, 0) - w.K * (s - s_ref);
    const auto f = [&](double tau, const LoopState& z) {
      LoopState dz;
      const State6 x = z.head<12>();
      dz.head<12>() = models::quadrotor_derivative<double>(P, x, u);
      dz[kXiX] = z[models::kX] - std::sin(0.1 * tau);
      dz[kXiY] = z[models::kY] - std::cos(0.1 * tau);
      dz[kXiZ] = z[models::kZ] + 0.3 * tau;
      dz[kXiPsi] = z[models::kPsi];
      return dz;
    };
    rk4_step(f, t, w.dt_s, s);
  }
  return s;
}

}  // namespace quadlab::sim
