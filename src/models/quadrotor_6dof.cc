#include "quadlab/models/quadrotor_6dof.h"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <cmath>

#include "quadlab/core/error.h"

namespace quadlab::models {
namespace {

void require_positive(double v, const std::string& where, const char* field) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw InputError(fmt::format("{}{} must be a positive finite number, got {}", where, field, v));
  }
}

void require_non_negative(double v, const std::string& where, const char* field) {
  if (!std::isfinite(v) || v < 0.0) {
    throw InputError(fmt::format("{}{} must be a finite number ≥ 0, got {}", where, field, v));
  }
}

}  // namespace

void QuadrotorParams::validate(const std::string& where) const {
  require_positive(mass_kg, where, "mass_kg");
  require_positive(gravity_m_s2, where, "gravity_m_s2");
  require_positive(Ixx_kg_m2, where, "Ixx_kg_m2");
  require_positive(Iyy_kg_m2, where, "Iyy_kg_m2");
  require_positive(Izz_kg_m2, where, "Izz_kg_m2");
  require_positive(arm_length_m, where, "arm_length_m");
  require_positive(thrust_coeff_N_s2, where, "Kf");
  require_positive(moment_coeff_N_m_s2, where, "Km");
  require_non_negative(rotor_inertia_kg_m2, where, "Jr_kg_m2");
  require_non_negative(gyro_rotor_speed_rad_s, where, "gyro_rotor_speed_rad_s");
}

Kinematics parse_kinematics(const std::string& name) {
  if (name == "small-angle") return Kinematics::kSmallAngle;
  if (name == "full-euler") return Kinematics::kFullEuler;
  throw InputError(fmt::format("unknown kinematics '{}' (expected 'small-angle' or 'full-euler')", name));
}

const char* to_string(Kinematics k) {
  return k == Kinematics::kSmallAngle ? "small-angle" : "full-euler";
}

Eigen::Matrix3d rotation_world_from_body(double phi, double theta, double psi) {
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return Rz * Ry * Rx;
}

Eigen::Vector3d body_angular_momentum(const QuadrotorParams& P, const State6& x) {
  return {P.Ixx_kg_m2 * x[kP], P.Iyy_kg_m2 * x[kQ],
          P.Izz_kg_m2 * x[kR] + P.rotor_inertia_kg_m2 * P.gyro_rotor_speed_rad_s};
}

const char* state_name(int index) {
  static const char* const names[kStateSize] = {"x",   "y",     "z",   "vx", "vy", "vz",
                                                "phi", "theta", "psi", "p",  "q",  "r"};
  if (index < 0 || index >= kStateSize) return "?";
  return names[index];
}

}  // namespace quadlab::models
