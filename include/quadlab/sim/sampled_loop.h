// The sampled-data closed-loop engine: a continuous state z (plant plus any continuous controller
// states such as integrators) integrated by fixed-step RK4, with the control computed once per
// step from z and the time at the step's start and held (zero-order hold) over the step.
//
//   for k = first … first + steps − 1:  t_k = k·dt,  u_k = control(t_k, z_k),
//                                        z_{k+1} = RK4 of ż = f(τ, z, u_k) over [t_k, t_k + dt]
//
// Fixed-size vectors, no allocation inside the loop; `f` and `control` are inlined templates.
#pragma once

#include <Eigen/Core>

#include "quadlab/sim/integrators.h"

namespace quadlab::sim {

/// Runs the loop above. `control(double t, const Vec& z) → U`, `f(double τ, const Vec& z,
/// const U& u) → Vec`, `observe(long k, double t, const Vec& z, const U& u)` is called after each
/// step with the new state (k = step index reached, t = k·dt) and the control that was held.
template <class Vec, class F, class Control, class Observe>
void run_sampled_loop(F&& f, Control&& control, Observe&& observe, Vec& z, double dt, long first_step,
                      long steps) {
  for (long k = first_step; k < first_step + steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const auto u = control(t, z);
    rk4_step([&](double tau, const Vec& s) { return f(tau, s, u); }, t, dt, z);
    observe(k + 1, static_cast<double>(k + 1) * dt, z, u);
  }
}

}  // namespace quadlab::sim
