// From time-domain specifications to desired closed-loop poles (thesis 000, section 2.3 / 3.4).
//
// For a settling time Ts [s] and a percent overshoot Mp:
//   ζ  = −ln(Mp/100) / √(π² + ln²(Mp/100))
//   ωn = c / (ζ·Ts),  c = 4 for the 2 % band (the classical rule the thesis uses; −ln 0.02 = 3.91),
//                     c = −ln(band) for any other band
//   poles −ζωn ± jωn√(1 − ζ²)
// Higher orders add real poles at factor·ζωn·(1 + spread·k), k = 0, 1, … (distinct, so that a
// single-input plant can be placed).
#pragma once

#include "quadlab/core/types.h"

namespace quadlab::design {

/// Options of poles_from_specs().
struct SpecsOptions {
  double band = 0.02;             ///< settling band, fraction of the final value, 0 < band < 1
  int order = 2;                  ///< number of poles (≥ 2)
  double extra_pole_factor = 5.0; ///< extra real poles at this multiple of the dominant ζωn
  double extra_pole_spread = 0.1; ///< k-th extra pole at factor·(1 + spread·k)·ζωn
};

/// Result of poles_from_specs(): ζ, ωn, the poles and exact second-order figures as a check.
struct SpecsResult {
  double zeta = 0.0;                  ///< damping ratio
  double wn_rad_s = 0.0;              ///< natural frequency [rad/s]
  double sigma_1_s = 0.0;             ///< ζωn [1/s]
  ComplexVector poles;                ///< `order` poles, dominant pair first
  double exact_settling_time_s = 0.0; ///< exact last exit from the band of the 2nd-order step
  double peak_time_s = 0.0;           ///< π/(ωn√(1−ζ²)); +Inf for ζ = 1
};

/// Desired poles from `settling_time_s` > 0 and `overshoot_pct` in [0, 100) (0 gives ζ = 1).
/// Throws InputError on values outside these ranges, a band outside (0, 1), order < 2, or a
/// non-positive extra-pole factor.
SpecsResult poles_from_specs(double settling_time_s, double overshoot_pct,
                             const SpecsOptions& options = {});

/// Exact settling time [s] of the unit step of ωn²/(s² + 2ζωn s + ωn²) for the band `band`:
/// the last time |y(t) − 1| = band. For ζ < 1 the error envelope peaks at t_k = kπ/ω_d with
/// value e^{−ζωn t_k}; the crossing after the last peak above the band is found by bisection.
/// ζ ≥ 1 (monotone response) by bisection on the whole decay. Throws InputError unless
/// ζ > 0, ωn > 0, 0 < band < 1.
double exact_settling_time(double zeta, double wn_rad_s, double band = 0.02);

}  // namespace quadlab::design
