/// \file
/// The rotor mixer of thesis 001 (eq. 3.3): rotor speeds Ω1..Ω4 → U1..U4, and its inverse, the
/// control allocation U → Ω with rotor-speed saturation.
///
/// Rotor numbering (docs/conventions.md): rotor 1 on +x_B (front), 2 on +y_B (right), 3 on −x_B
/// (rear), 4 on −y_B (left), each at distance l from the centre of mass. Rotors 1 and 3 produce a
/// positive reaction moment about z_B (down), 2 and 4 a negative one.
///
/// ~~~
///   U1 = Kf (Ω1² + Ω2² + Ω3² + Ω4²)        total thrust [N]
///   U2 = Kf l (Ω4² − Ω2²)                  roll moment L [N·m]   (eq. 2.31)
///   U3 = Kf l (Ω1² − Ω3²)                  pitch moment M [N·m]  (eq. 2.32)
///   U4 = Km (Ω1² − Ω2² + Ω3² − Ω4²)        yaw moment N [N·m]    (eq. 2.30)
/// ~~~
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>

#include "quadlab/models/quadrotor_6dof.h"

namespace quadlab::models {

using RotorSpeeds = Eigen::Vector4d;  ///< Ω1..Ω4 [rad/s], rotor order of the file comment

/// Rotor-speed limits [rad/s]. `max_rad_s` = +∞ disables the upper limit.
struct RotorLimits {
  double min_rad_s = 0.0;  ///< lowest speed a rotor is commanded to [rad/s] (≥ 0)
  double max_rad_s = std::numeric_limits<double>::infinity();  ///< highest speed [rad/s] (> min)
  /// Throws InputError unless 0 ≤ min < max (max may be +∞) and both are not NaN.
  void validate(const std::string& where = "") const;
};

/// Result of an allocation: the rotor speeds actually commanded, the inputs they produce, and
/// whether any rotor was clipped.
struct Allocation {
  RotorSpeeds rotor_speeds_rad_s = RotorSpeeds::Zero();  ///< Ω1..Ω4 commanded, within the limits [rad/s]
  Input6 achieved = Input6::Zero();  ///< mix(rotor_speeds): equals the request if not saturated
  bool saturated = false;  ///< true if some rotor was clipped (or the request was not finite)
};

/// The linear map between squared rotor speeds and U (eq. 3.3) and its exact inverse.
class Mixer {
 public:
  /// Throws InputError (via QuadrotorParams::validate) for non-positive Kf, Km or l.
  explicit Mixer(const QuadrotorParams& params);

  /// U = M·[Ω1² … Ω4²] (eq. 3.3).
  Input6 mix(const RotorSpeeds& rotor_speeds_rad_s) const { return M_ * rotor_speeds_rad_s.cwiseAbs2(); }

  /// Squared rotor speeds w = M⁻¹·U that produce `u` exactly (entries may be negative: such a
  /// request cannot be produced by real rotors).
  Eigen::Vector4d squared_speeds(const Input6& u) const { return M_inv_ * u; }

  /// Allocation with saturation: Ω_i = clamp(√max(w_i, 0), min, max) for w = M⁻¹ u. The
  /// achieved input is mix(Ω). Never throws; non-finite requests give NaN speeds and saturated.
  Allocation allocate(const Input6& u, const RotorLimits& limits) const;

  /// The 4×4 mixing matrix M of eq. 3.3: U = M·[Ω1² … Ω4²].
  const Eigen::Matrix4d& matrix() const { return M_; }
  /// M⁻¹, computed once at construction: [Ω1² … Ω4²] = M⁻¹·U.
  const Eigen::Matrix4d& inverse() const { return M_inv_; }

 private:
  Eigen::Matrix4d M_;
  Eigen::Matrix4d M_inv_;
};

}  // namespace quadlab::models
