// Test fixture (tests only): the linear models of thesis 001 (6-DOF quadrotor), built directly
// from its equations and its MATLAB script (section 7, "Anexos"), with the script's Bryson
// weights. The nonlinear model and its linearization live in models/ (written separately);
// these matrices are the thesis's own linear models, for reproducing its gains (SPEC.md).
#pragma once

#include <cmath>
#include <numbers>

#include "quadlab/core/types.h"

namespace quadlab::design::testdata {

struct LinearLoop {
  Matrix A, B, C, Q, R;
};

inline constexpr double kG = 9.81;        // [m/s²]
inline constexpr double kMass = 1.03;     // [kg]
inline constexpr double kIxx = 0.01683;   // [kg·m²]
inline constexpr double kIyyScript = 0.01638;  // [kg·m²] the script's value (reproduces eq. 3.44)
inline constexpr double kIyyTable = 0.01683;   // [kg·m²] Table 4.1's value
inline constexpr double kIzz = 0.02834;   // [kg·m²]
inline constexpr double kJr = 5e-5;       // [kg·m²] rotor inertia
inline constexpr double kOmega = 250.0;   // [rad/s] the script's nominal rotor speed

inline Eigen::VectorXd diag_inv_sq(std::initializer_list<double> maxima) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(maxima.size()));
  Eigen::Index i = 0;
  for (double x : maxima) v(i++) = 1.0 / (x * x);
  return v;
}

/// Altitude loop, states (z [m], vz [m/s], dz = ∫(r − z) [m·s]), input thrust deviation [N];
/// NED (z down): v̇z = −ΔF/m. Augmented form Ã = [A 0; −C 0], B̃ = [B; 0].
inline LinearLoop altitude() {
  LinearLoop l;
  l.A = Matrix::Zero(3, 3);
  l.A(0, 1) = 1.0;
  l.A(2, 0) = -1.0;
  l.B = Matrix::Zero(3, 1);
  l.B(1, 0) = -1.0 / kMass;
  l.C = Matrix::Zero(1, 3);
  l.C(0, 0) = 1.0;
  l.Q = diag_inv_sq({1000.0, 10.0 / 3.6, 1.0 * 0.1}).asDiagonal();
  l.R = diag_inv_sq({10.0}).asDiagonal();
  return l;
}

/// Attitude loop, 11 states (vx vy φ θ ψ p q r dφ dθ dψ), inputs (L, M, N) torques [N·m].
/// Hover linearization with the rotor gyroscopic term Jr·Ω (eq. 2.33).
inline LinearLoop attitude(double Iyy = kIyyScript) {
  using std::numbers::pi;
  LinearLoop l;
  l.A = Matrix::Zero(11, 11);
  l.A(0, 3) = -kG;                 // v̇x = −g θ
  l.A(1, 2) = kG;                  // v̇y =  g φ
  l.A(2, 5) = 1.0;                 // φ̇ = p
  l.A(3, 6) = 1.0;                 // θ̇ = q
  l.A(4, 7) = 1.0;                 // ψ̇ = r
  l.A(5, 6) = -kJr * kOmega / kIxx;  // ṗ = −Jr Ω q / Ixx + L / Ixx
  l.A(6, 5) = kJr * kOmega / Iyy;    // q̇ =  Jr Ω p / Iyy + M / Iyy
  l.A(8, 2) = -1.0;                // ḋφ = −φ (+ r)
  l.A(9, 3) = -1.0;
  l.A(10, 4) = -1.0;
  l.B = Matrix::Zero(11, 3);
  l.B(5, 0) = 1.0 / kIxx;
  l.B(6, 1) = 1.0 / Iyy;
  l.B(7, 2) = 1.0 / kIzz;
  l.C = Matrix::Zero(3, 11);
  l.C(0, 2) = l.C(1, 3) = l.C(2, 4) = 1.0;
  const double d10 = pi * 10.0 / 180.0;
  l.Q = diag_inv_sq({10.0 / 3.6, 10.0 / 3.6, d10, d10, pi * 360.0 / 180.0, pi, pi, pi,
                     pi * 10.0 * 0.1 / 180.0, pi * 10.0 * 0.1 / 180.0,
                     pi * 360.0 * 0.1 / 180.0})
            .asDiagonal();
  l.R = diag_inv_sq({2.0, 10.0, 1.0}).asDiagonal();
  return l;
}

/// XY loop, states (x, y, vx, vy, dx, dy), inputs (φ, θ) [rad]: v̇x = −g θ, v̇y = g φ.
inline LinearLoop xy() {
  using std::numbers::pi;
  LinearLoop l;
  l.A = Matrix::Zero(6, 6);
  l.A(0, 2) = 1.0;
  l.A(1, 3) = 1.0;
  l.A(4, 0) = -1.0;
  l.A(5, 1) = -1.0;
  l.B = Matrix::Zero(6, 2);
  l.B(2, 1) = -kG;
  l.B(3, 0) = kG;
  l.C = Matrix::Zero(2, 6);
  l.C(0, 0) = l.C(1, 1) = 1.0;
  const double d10 = pi * 10.0 / 180.0;
  l.Q = diag_inv_sq({100.0, 100.0, d10, d10, 0.01, 0.01}).asDiagonal();
  l.R = diag_inv_sq({10.0, 10.0}).asDiagonal();
  return l;
}

}  // namespace quadlab::design::testdata
