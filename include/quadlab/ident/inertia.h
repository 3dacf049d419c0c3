/// \file
/// Moment of inertia of the rig from its geometry (thesis 000, eq. 2.29):
/// ~~~
///   Jx = 2/5·m·R² + 2·l²·M
/// ~~~
/// a solid sphere (the central structure, mass m, radius R) plus two point masses M (the motors)
/// at distance l from the pivot. Thesis values m 0.352 kg, R 0.235 m, M 0.067 kg, l 0.21 m give
/// Jx = 0.01368508 kg·m².
#pragma once

namespace quadlab::ident {

/// Geometry and masses of the 1-DOF rig for eq. 2.29: a solid sphere (the central structure)
/// centred on the pivot plus two equal point masses (the motors) on the arm. All fields SI; every
/// field must be set (the defaults of 0 are rejected by sphere_and_point_masses_inertia).
struct RigGeometry {
  double body_mass_kg = 0.0;     ///< m, mass of the central structure (sphere model) [kg]
  double body_radius_m = 0.0;    ///< R, radius of that sphere [m]
  double motor_mass_kg = 0.0;    ///< M, mass of each of the two motors (point masses) [kg]
  double arm_length_m = 0.0;     ///< l, distance from the pivot to each motor axis [m]
};

/// Jx [kg·m²] by eq. 2.29. Throws InputError naming the field if a mass or length is negative or
/// non-finite, or if the result is not positive.
double sphere_and_point_masses_inertia(const RigGeometry& g);

}  // namespace quadlab::ident
