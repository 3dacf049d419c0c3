/// \file
/// Step-response metrics with MATLAB's stepinfo definitions (SPEC.md, "Step-metric definitions"),
/// on a system or on sampled data such as a logged experiment.
///
/// With y0 the value before the step, yf the final value, Δ = yf − y0 (the step) and s = sign(Δ),
/// every level is a fraction f of the way from y0 to yf, L(f) = y0 + f·Δ, and "reaches" means
/// s·(y − L) ≥ 0 for the first time (interpolated between samples):
/// ~~~
///   RiseTime        t(reaches L(hi)) − t(reaches L(lo)), limits [lo, hi] = [0.1, 0.9] by default
///   RiseTime0to100  t(reaches L(1) = yf)                          (used by thesis 001, Table 4.2)
///   DelayTime       t(reaches L(0.5))                             (thesis 001)
///   SettlingTime    last time |y − yf| leaves the band ST·|Δ| (ST = 0.02 by default),
///                   interpolated; 0 if the response never leaves it. The band is relative to the
///                   step size |Δ|, which for y0 = 0 is MATLAB's |yf|.
///   SettlingMin/Max min / max of y once it has risen (t ≥ t(reaches L(hi))); for a system, an
///                   extreme still being approached at the end of the horizon is its limit yf
///   Overshoot       100·max(0, max s·(y − yf)) / |Δ|   [%]
///   Undershoot      100·max(0, max −s·(y − y0)) / |Δ|  [%]  (initial motion the wrong way)
///   Peak, PeakTime  max |y − y0| and the time it occurs; for a system whose |y − y0| approaches
///                   |Δ| from below, Peak = |Δ| and PeakTime is null (t → ∞)
/// ~~~
/// Times are measured from the step. A metric that does not exist (the response never reaches a
/// level, never settles, does not converge) is std::nullopt and `notes` says why — never a crash
/// and never a made-up number. These are the failure classes of python-control issues #337
/// (negative steps), #554 (feedthrough: y(0+) ≠ y0), #564 (integrating systems) and #591 (peak of
/// an asymptotic response depends on the time vector).
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "quadlab/core/types.h"
#include "quadlab/lti/state_space.h"

namespace quadlab::lti {

/// The definitions' parameters (MATLAB's stepinfo options of the same meaning).
struct StepInfoOptions {
  /// SettlingTimeThreshold: half-width of the settling band as a fraction of |Δ| (0 < ST < 1).
  double settling_band = 0.02;
  /// RiseTimeLimits, lower: fraction lo of Δ where the rise time starts (0 ≤ lo < hi).
  double rise_low = 0.1;
  /// RiseTimeLimits, upper: fraction hi of Δ where the rise time ends (lo < hi ≤ 1); also the
  /// level after which SettlingMin/Max are taken.
  double rise_high = 0.9;
};

/// Step-response metrics (definitions in the file comment). Times are seconds from the step;
/// levels are in the units of y. Each metric is nullopt when it does not exist, with a note.
struct StepInfo {
  std::optional<double> rise_time_s;         ///< RiseTime: from L(lo) to L(hi) [s]
  std::optional<double> settling_time_s;     ///< SettlingTime: last exit from the band [s]
  std::optional<double> settling_min;        ///< SettlingMin: min of y after reaching L(hi)
  std::optional<double> settling_max;        ///< SettlingMax: max of y after reaching L(hi)
  std::optional<double> overshoot_percent;   ///< Overshoot beyond yf, % of |Δ| (≥ 0)
  std::optional<double> undershoot_percent;  ///< Undershoot: initial motion away from yf, % of |Δ|
  std::optional<double> peak;                ///< Peak: max |y − y0| (units of y)
  std::optional<double> peak_time_s;         ///< PeakTime: when Peak occurs [s]; null if t → ∞
  std::optional<double> delay_time_s;        ///< DelayTime: first reaching L(0.5) [s]
  std::optional<double> rise_time_0to100_s;  ///< first reaching yf = L(1) [s] (thesis 001)
  double y_initial = 0.0;  ///< y0 used (0 for a system; estimated or given for data)
  double y_final = 0.0;    ///< yf used (DC gain for a system; estimated or given for data)
  std::vector<std::string> notes;  ///< why a metric is missing, how y0/yf were estimated, …
};

/// Metrics of the unit-step response from rest of input `input` to output `output` (0-based).
/// y0 = 0 (the value before the step, as MATLAB's stepinfo(sys)), yf = the DC gain.
/// Continuous systems: simulated exactly on a uniform grid whose horizon is doubled until the
/// response settles (at most 2^12 × the automatic one) and whose step is halved until every
/// metric agrees to 1e-9 relative between two grids; each crossing and extremum is located to
/// ~1e-12 s by root finding on the exact intersample response. Discrete systems: on their
/// samples, crossings interpolated linearly.
/// An integrating or divergent response gives null metrics with a note (not an exception).
/// Throws InputError for an out-of-range input/output or invalid options.
StepInfo step_info(const StateSpace& sys, Eigen::Index input = 0, Eigen::Index output = 0,
                   const StepInfoOptions& options = {});

/// Options of step_info on sampled data: the definitions' parameters, and how y0 and yf are
/// obtained when they are not given.
struct DataStepInfoOptions {
  StepInfoOptions metrics;  ///< settling band and rise limits, as for a system
  /// Time [s] at which the step is applied; samples before it only estimate y0. NaN: t[0].
  double step_time_s = std::numeric_limits<double>::quiet_NaN();
  /// y0 when known (e.g. the reference before the step); nullopt: estimated over
  /// initial_window_s.
  std::optional<double> y_initial;
  /// yf when known (e.g. the reference after the step); nullopt: estimated over
  /// final_window_fraction.
  std::optional<double> y_final;
  /// y0 = mean of y over [step_time − initial_window_s, step_time] (0: the last sample at or
  /// before the step time).
  double initial_window_s = 0.0;
  /// yf = mean of y over the last `final_window_fraction` of the record after the step
  /// (0 < f ≤ 1; MATLAB uses the last sample, which is noise-sensitive).
  double final_window_fraction = 0.1;
};

/// Metrics of a sampled step response y(t) (N ≥ 2 samples, t strictly increasing): y(0) ≠ 0,
/// negative steps and noise are fine; crossings are interpolated linearly between samples and
/// extremes are sample values. Times are measured from the step time.
/// Throws InputError on size mismatch, fewer than 2 samples after the step, non-finite values,
/// non-increasing time or invalid options.
StepInfo step_info(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& y,
                   const DataStepInfoOptions& options = {});

}  // namespace quadlab::lti
