// Summary statistics (montecarlo/statistics.h).
#include "quadlab/montecarlo/statistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadlab::montecarlo {

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("percentile of an empty set");
  if (!(p >= 0.0 && p <= 100.0)) throw std::invalid_argument("percentile must be in [0, 100]");
  const double h = static_cast<double>(sorted.size() - 1) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

MetricSummary summarize(const std::vector<std::optional<double>>& values, const std::vector<long>& run_index) {
  if (values.size() != run_index.size()) throw std::invalid_argument("summarize: values and run indices differ in size");
  MetricSummary s;
  std::vector<double> v;
  v.reserve(values.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!values[i] || !std::isfinite(*values[i])) continue;
    const double x = *values[i];
    if (v.empty() || x < s.min) {
      s.min = x;
      s.min_run = run_index[i];
    }
    if (v.empty() || x > s.max) {
      s.max = x;
      s.max_run = run_index[i];
    }
    v.push_back(x);
    sum += x;
  }
  s.count = v.size();
  if (v.empty()) return s;
  s.mean = sum / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  std::sort(v.begin(), v.end());
  s.p5 = percentile(v, 5);
  s.p50 = percentile(v, 50);
  s.p95 = percentile(v, 95);
  return s;
}

std::optional<double> correlation(const std::vector<double>& x, const std::vector<std::optional<double>>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("correlation: sizes differ");
  std::vector<double> a, b;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (y[i] && std::isfinite(*y[i]) && std::isfinite(x[i])) {
      a.push_back(x[i]);
      b.push_back(*y[i]);
    }
  }
  if (a.size() < 3) return std::nullopt;
  const double n = static_cast<double>(a.size());
  double ma = 0.0, mb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (!(saa > 0.0) || !(sbb > 0.0)) return std::nullopt;
  return sab / std::sqrt(saa * sbb);
}

}  // namespace quadlab::montecarlo
