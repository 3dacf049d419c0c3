// Fixed-step explicit integrators on fixed-size Eigen vectors (no allocation).
#pragma once

#include <Eigen/Core>

namespace quadlab::sim {

/// One classical Runge–Kutta (RK4) step of ẋ = f(t, x) from t to t + h [s]:
///   k1 = f(t, x), k2 = f(t + h/2, x + h/2·k1), k3 = f(t + h/2, x + h/2·k2), k4 = f(t + h, x + h·k3)
///   x ← x + h/6·(k1 + 2k2 + 2k3 + k4).
/// `f` is called as f(double t, const Vec& x) → Vec, exactly four times, in stage order.
template <class Vec, class F>
void rk4_step(F&& f, double t, double h, Vec& x) {
  const Vec k1 = f(t, x);
  const Vec k2 = f(t + 0.5 * h, Vec(x + (0.5 * h) * k1));
  const Vec k3 = f(t + 0.5 * h, Vec(x + (0.5 * h) * k2));
  const Vec k4 = f(t + h, Vec(x + h * k3));
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace quadlab::sim
