#include "quadlab/models/mixer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "quadlab/core/error.h"
#include "quadlab/models/motor.h"

namespace quadlab::models {

void RotorLimits::validate(const std::string& where) const {
  if (std::isnan(min_rad_s) || std::isnan(max_rad_s) || !std::isfinite(min_rad_s) || min_rad_s < 0.0 ||
      !(max_rad_s > min_rad_s)) {
    throw InputError(fmt::format(
        "{}rotor speed limits must satisfy 0 ≤ min_rad_s < max_rad_s, got min {} and max {}", where,
        min_rad_s, max_rad_s));
  }
}

void MotorLag::validate(const std::string& where) const {
  if (!std::isfinite(time_constant_s) || time_constant_s < 0.0) {
    throw InputError(fmt::format("{}motor time_constant_s must be a finite number ≥ 0, got {}", where,
                                 time_constant_s));
  }
}

Mixer::Mixer(const QuadrotorParams& params) {
  params.validate();
  const double kf = params.thrust_coeff_N_s2;
  const double kfl = kf * params.arm_length_m;
  const double km = params.moment_coeff_N_m_s2;
  M_ << kf, kf, kf, kf,        //
      0.0, -kfl, 0.0, kfl,     //
      kfl, 0.0, -kfl, 0.0,     //
      km, -km, km, -km;
  // Closed-form inverse (columns: U1, U2, U3, U4).
  M_inv_ << 1 / (4 * kf), 0.0, 1 / (2 * kfl), 1 / (4 * km),  //
      1 / (4 * kf), -1 / (2 * kfl), 0.0, -1 / (4 * km),      //
      1 / (4 * kf), 0.0, -1 / (2 * kfl), 1 / (4 * km),       //
      1 / (4 * kf), 1 / (2 * kfl), 0.0, -1 / (4 * km);
}

Allocation Mixer::allocate(const Input6& u, const RotorLimits& limits) const {
  Allocation a;
  const Eigen::Vector4d w = M_inv_ * u;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(w[i])) {
      a.rotor_speeds_rad_s[i] = std::numeric_limits<double>::quiet_NaN();
      a.saturated = true;
      continue;
    }
    const double omega = std::sqrt(std::max(w[i], 0.0));
    const double clipped = std::clamp(omega, limits.min_rad_s, limits.max_rad_s);
    if (clipped != omega || w[i] < 0.0) a.saturated = true;
    a.rotor_speeds_rad_s[i] = clipped;
  }
  a.achieved = mix(a.rotor_speeds_rad_s);
  return a;
}

}  // namespace quadlab::models
