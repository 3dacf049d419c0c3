// Summary statistics of Monte Carlo metrics, computed in a fixed order so that the same values
// give bit-identical results however they were produced (threads, shards).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace quadlab::montecarlo {

/// One scalar result of a run: `scenario.name` in results.json, e.g. "step_x.overshoot_percent".
struct MetricInfo {
  std::string scenario;  ///< "step_phi", "tracking_helix", ...
  std::string name;      ///< "overshoot_percent", "settling_time_s", "rms_error_m", ...
  std::string unit;      ///< "%", "s", "rad", "m"
  /// "scenario.name".
  std::string key() const { return scenario + "." + name; }
};

/// Distribution of one metric over the runs where it exists.
struct MetricSummary {
  std::size_t count = 0;   ///< runs with a finite value (the others are missing: diverged, never settled)
  double mean = 0.0;       ///< arithmetic mean, summed in run-index order
  double std = 0.0;        ///< sample standard deviation (n − 1 in the denominator; 0 when count < 2)
  double min = 0.0;        ///< smallest finite value
  double max = 0.0;        ///< largest finite value
  double p5 = 0.0;         ///< 5th percentile (percentile())
  double p50 = 0.0;        ///< median (percentile())
  double p95 = 0.0;        ///< 95th percentile (percentile())
  long min_run = -1;       ///< run index of the minimum (the lowest such index on ties)
  long max_run = -1;       ///< run index of the maximum (the lowest such index on ties)
};

/// The p-th percentile (0 ≤ p ≤ 100) of `sorted` (ascending, non-empty) by linear interpolation
/// between order statistics (Hyndman & Fan type 7, numpy's default): h = (n − 1)·p/100,
/// q = x[⌊h⌋] + (h − ⌊h⌋)·(x[⌊h⌋+1] − x[⌊h⌋]). Throws std::invalid_argument on an empty input
/// or p outside [0, 100].
double percentile(const std::vector<double>& sorted, double p);

/// Summary of `values` (one entry per run, in run-index order; `run_index[i]` is the run of
/// values[i]); missing or non-finite values are skipped. All fields zero / −1 when no value
/// exists. Throws std::invalid_argument if the sizes differ.
MetricSummary summarize(const std::vector<std::optional<double>>& values, const std::vector<long>& run_index);

/// Pearson correlation of the pairs (x[i], y[i]) where y[i] exists and both are finite; nullopt
/// when fewer than 3 pairs exist or either variable is constant. Throws std::invalid_argument if
/// the sizes differ.
std::optional<double> correlation(const std::vector<double>& x, const std::vector<std::optional<double>>& y);

}  // namespace quadlab::montecarlo
