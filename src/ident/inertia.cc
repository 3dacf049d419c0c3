#include "quadlab/ident/inertia.h"

#include <fmt/format.h>

#include <cmath>

#include "quadlab/core/error.h"

namespace quadlab::ident {
namespace {
void require_nonnegative(double v, const char* field) {
  if (!std::isfinite(v) || v < 0.0) {
    throw InputError(fmt::format("{} must be a non-negative finite number, got {}", field, v));
  }
}
}  // namespace

double sphere_and_point_masses_inertia(const RigGeometry& g) {
  require_nonnegative(g.body_mass_kg, "body_mass_kg");
  require_nonnegative(g.body_radius_m, "body_radius_m");
  require_nonnegative(g.motor_mass_kg, "motor_mass_kg");
  require_nonnegative(g.arm_length_m, "arm_length_m");
  const double J = 0.4 * g.body_mass_kg * g.body_radius_m * g.body_radius_m +
                   2.0 * g.arm_length_m * g.arm_length_m * g.motor_mass_kg;
  if (!(J > 0.0)) throw InputError("the rig's moment of inertia (eq. 2.29) is zero");
  return J;
}

}  // namespace quadlab::ident
