#include "quadlab/ident/thrust_curve.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "quadlab/core/error.h"

namespace quadlab::ident {

double newtons_per(ThrustUnit u) {
  switch (u) {
    case ThrustUnit::kNewton: return 1.0;
    case ThrustUnit::kMilliNewton: return 1e-3;
    case ThrustUnit::kGram:
    case ThrustUnit::kGramForce: return 9.80665e-3;
  }
  return 1.0;
}

ThrustUnit parse_thrust_unit(const std::string& name) {
  if (name == "N") return ThrustUnit::kNewton;
  if (name == "mN") return ThrustUnit::kMilliNewton;
  if (name == "g") return ThrustUnit::kGram;
  if (name == "gf") return ThrustUnit::kGramForce;
  throw InputError(fmt::format("unknown thrust unit '{}' (accepted: N, mN, g, gf)", name));
}

const char* to_string(ThrustUnit u) {
  switch (u) {
    case ThrustUnit::kNewton: return "N";
    case ThrustUnit::kMilliNewton: return "mN";
    case ThrustUnit::kGram: return "g";
    case ThrustUnit::kGramForce: return "gf";
  }
  return "?";
}

ThrustCurve fit_thrust_curve(const Eigen::Ref<const Vector>& signal_us,
                             const Eigen::Ref<const Vector>& thrust,
                             const std::optional<Vector>& sigma,
                             const ThrustCurveOptions& options) {
  if (signal_us.size() != thrust.size()) {
    throw InputError(fmt::format("the signal and thrust columns have different lengths ({} and {})",
                                 signal_us.size(), thrust.size()));
  }
  if (signal_us.size() < 2) {
    throw InputError(fmt::format("a thrust curve needs at least 2 points, got {}", signal_us.size()));
  }
  require_finite(signal_us, "signal");
  require_finite(thrust, "thrust");
  const double k = newtons_per(options.unit);
  ThrustCurve c;
  c.rows = static_cast<std::size_t>(signal_us.size());
  const Vector thrust_N = thrust * k;

  if (sigma) {
    c.fit = fit_line_wls(signal_us, thrust_N, *sigma * k);
    c.method = "wls";
    return c;
  }

  std::map<double, std::vector<double>> by_signal;
  for (Eigen::Index i = 0; i < signal_us.size(); ++i) by_signal[signal_us(i)].push_back(thrust_N(i));
  if (by_signal.size() < 2) {
    throw InputError(fmt::format(
        "all {} signals are equal ({} us): the slope of the thrust curve is undetermined",
        signal_us.size(), signal_us(0)));
  }
  const bool repeats = by_signal.size() < static_cast<std::size_t>(signal_us.size());
  if (!repeats || options.grouping == Grouping::kNone) {
    c.fit = fit_line_ols(signal_us, thrust_N);
    c.method = "ols";
    return c;
  }
  Vector x(static_cast<Eigen::Index>(by_signal.size())), y(x.size()), s(x.size());
  Eigen::Index j = 0;
  for (const auto& [sig, values] : by_signal) {
    const auto n = values.size();
    if (n < 2) {
      throw InputError(fmt::format(
          "signal {} us has a single sample while other signals repeat: grouping needs at least 2 "
          "samples per signal (or give a sigma column, or no repeats)",
          sig));
    }
    double mean = 0.0;
    for (double v : values) mean += v;
    mean /= static_cast<double>(n);
    double ss = 0.0;
    for (double v : values) ss += (v - mean) * (v - mean);
    const double sd = std::sqrt(ss / static_cast<double>(n - 1));
    const double se = sd / std::sqrt(static_cast<double>(n));
    if (!(se > 0.0)) {
      throw InputError(fmt::format(
          "the {} samples at signal {} us are all equal: their standard deviation is zero, so "
          "they cannot be weighted (give a sigma column)",
          n, sig));
    }
    c.groups.push_back({sig, mean, se, n});
    x(j) = sig;
    y(j) = mean;
    s(j) = se;
    ++j;
  }
  c.fit = fit_line_wls(x, y, s);
  c.method = "wls-grouped";
  return c;
}

}  // namespace quadlab::ident
