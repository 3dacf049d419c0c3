#include "quadlab/design/specs.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "quadlab/core/error.h"

namespace quadlab::design {
namespace {

// Bisection for the root of f on [a, b] with f(a)·f(b) ≤ 0, to machine precision in t.
template <class F>
double bisect(F f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200 && b - a > 4 * std::numeric_limits<double>::epsilon() * b; ++i) {
    const double m = 0.5 * (a + b);
    const double fm = f(m);
    if ((fm > 0) == (fa > 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace

double exact_settling_time(double zeta, double wn, double band) {
  if (!(zeta > 0.0) || !std::isfinite(zeta)) throw InputError("zeta must be positive");
  if (!(wn > 0.0) || !std::isfinite(wn)) throw InputError("wn must be positive");
  if (!(band > 0.0 && band < 1.0)) throw InputError("the settling band must lie in (0, 1)");
  const double sigma = zeta * wn;
  if (zeta >= 1.0) {
    // Monotone: error e(t) = 1 − y(t) decreasing from 1 to 0.
    const auto err = [&](double t) {
      if (zeta == 1.0) return (1.0 + wn * t) * std::exp(-wn * t);
      const double r = std::sqrt(zeta * zeta - 1.0);
      const double s1 = wn * (zeta - r), s2 = wn * (zeta + r);
      return (s2 * std::exp(-s1 * t) - s1 * std::exp(-s2 * t)) / (s2 - s1);
    };
    double hi = 1.0 / sigma;
    while (err(hi) > band) hi *= 2.0;
    return bisect([&](double t) { return err(t) - band; }, 0.0, hi);
  }
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double phi = std::acos(zeta);
  const auto err = [&](double t) {
    return std::exp(-sigma * t) * std::sin(wd * t + phi) / std::sqrt(1.0 - zeta * zeta);
  };
  // Last extremum t_k = kπ/ω_d whose |error| e^{−σ t_k} exceeds the band.
  const double period = std::numbers::pi / wd;
  const auto k = static_cast<long>(std::floor(std::log(1.0 / band) / (sigma * period)));
  const double tk = static_cast<double>(k) * period;
  const double tz = (static_cast<double>(k + 1) * std::numbers::pi - phi) / wd;  // next zero
  return bisect([&](double t) { return std::abs(err(t)) - band; }, tk, tz);
}

SpecsResult poles_from_specs(double settling_time_s, double overshoot_pct,
                             const SpecsOptions& o) {
  if (!(settling_time_s > 0.0) || !std::isfinite(settling_time_s)) {
    throw InputError(fmt::format("the settling time must be a positive number of seconds, got {}",
                                 settling_time_s));
  }
  if (!(overshoot_pct >= 0.0 && overshoot_pct < 100.0)) {
    throw InputError(fmt::format("the overshoot must lie in [0, 100) percent, got {}", overshoot_pct));
  }
  if (!(o.band > 0.0 && o.band < 1.0)) {
    throw InputError(fmt::format("the settling band must lie in (0, 1), got {}", o.band));
  }
  if (o.order < 2) throw InputError(fmt::format("the order must be at least 2, got {}", o.order));
  if (!(o.extra_pole_factor > 0.0) || !(o.extra_pole_spread >= 0.0)) {
    throw InputError("the extra-pole factor must be positive and the spread non-negative");
  }
  SpecsResult r;
  if (overshoot_pct == 0.0) {
    r.zeta = 1.0;
  } else {
    const double l = std::log(overshoot_pct / 100.0);
    r.zeta = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  }
  const double c = o.band == 0.02 ? 4.0 : -std::log(o.band);
  r.wn_rad_s = c / (r.zeta * settling_time_s);
  r.sigma_1_s = r.zeta * r.wn_rad_s;
  const double wd = r.wn_rad_s * std::sqrt(std::max(0.0, 1.0 - r.zeta * r.zeta));
  r.poles.resize(o.order);
  r.poles(0) = Complex(-r.sigma_1_s, wd);
  r.poles(1) = Complex(-r.sigma_1_s, -wd);
  for (int k = 0; k + 2 < o.order; ++k) {
    r.poles(k + 2) = -o.extra_pole_factor * (1.0 + o.extra_pole_spread * k) * r.sigma_1_s;
  }
  r.exact_settling_time_s = exact_settling_time(r.zeta, r.wn_rad_s, o.band);
  r.peak_time_s = wd > 0.0 ? std::numbers::pi / wd : std::numeric_limits<double>::infinity();
  return r;
}

}  // namespace quadlab::design
