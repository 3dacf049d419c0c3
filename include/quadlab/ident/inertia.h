// Moment of inertia of the rig from its geometry (thesis 000, eq. 2.29):
//   Jx = 2/5·m·R² + 2·l²·M
// a solid sphere (the central structure, mass m, radius R) plus two point masses M (the motors)
// at distance l from the pivot. Thesis values m 0.352 kg, R 0.235 m, M 0.067 kg, l 0.21 m give
// Jx = 0.01368508 kg·m².
#pragma once

namespace quadlab::ident {

struct RigGeometry {
  double body_mass_kg = 0.0;     ///< m, mass of the central structure (sphere model)
  double body_radius_m = 0.0;    ///< R
  double motor_mass_kg = 0.0;    ///< M, each motor (point mass)
  double arm_length_m = 0.0;     ///< l, pivot to motor axis
};

/// Jx [kg·m²] by eq. 2.29. Throws InputError naming the field if a mass or length is negative or
/// non-finite, or if the result is not positive.
double sphere_and_point_masses_inertia(const RigGeometry& g);

}  // namespace quadlab::ident
