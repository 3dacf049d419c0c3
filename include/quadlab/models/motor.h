/// \file
/// Optional first-order motor lag between the commanded and the actual rotor speed:
/// ~~~
///   Ω̇_i = (Ω_cmd,i − Ω_i) / τ          τ = time constant [s]
/// ~~~
/// The thesis assumes instantaneous rotors (τ = 0); the simulators accept τ > 0 to show its effect.
#pragma once

#include <string>

#include "quadlab/models/mixer.h"

namespace quadlab::models {

/// The first-order motor lag of the file comment, applied to each rotor's speed.
struct MotorLag {
  double time_constant_s = 0.0;  ///< τ [s]; 0 = no lag (rotor speed follows the command)

  bool enabled() const { return time_constant_s > 0.0; }  ///< true when τ > 0 (rotor speeds are states)
  /// Throws InputError unless τ is finite and ≥ 0.
  void validate(const std::string& where = "") const;

  /// Ω̇ = (Ω_cmd − Ω)/τ [rad/s²]. Requires enabled().
  RotorSpeeds derivative(const RotorSpeeds& omega_rad_s, const RotorSpeeds& command_rad_s) const {
    return (command_rad_s - omega_rad_s) / time_constant_s;
  }
};

}  // namespace quadlab::models
