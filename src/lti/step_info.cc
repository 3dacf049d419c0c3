#include "quadlab/lti/step_info.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "quadlab/core/error.h"
#include "quadlab/lti/analysis.h"
#include "quadlab/lti/c2d.h"
#include "quadlab/lti/response.h"

namespace quadlab::lti {
namespace {

// How values between samples are obtained. The linear version interpolates (data, discrete
// systems); the exact version re-evaluates a continuous system's response (systems).
class Sampler {
 public:
  Sampler(const Vector& t, const Vector& y) : t_(t), y_(y) {}
  virtual ~Sampler() = default;
  const Vector& t() const { return t_; }
  const Vector& y() const { return y_; }
  Eigen::Index size() const { return t_.size(); }

  /// Time in [t_k, t_{k+1}] where y crosses `level` (y_k and y_{k+1} on opposite sides or equal).
  virtual double crossing(Eigen::Index k, double level) const {
    const double a = y_(k) - level, b = y_(k + 1) - level;
    if (a == b) return t_(k);
    const double f = std::clamp(a / (a - b), 0.0, 1.0);
    return t_(k) + f * (t_(k + 1) - t_(k));
  }
  /// Refined local extremum of σ·y near sample k (σ = ±1): {time, value of y}.
  virtual std::pair<double, double> extremum(Eigen::Index k, double /*sigma*/) const {
    return {t_(k), y_(k)};
  }

 protected:
  Vector t_, y_;
};

// Exact intersample response of a continuous system driven by a unit step on input j:
// x(t_k + τ) = e^{Aτ} x_k + ∫₀^τ e^{As} ds b_j, y = c x + d, ẏ = c (A x + b_j).
class ExactSampler final : public Sampler {
 public:
  ExactSampler(const Vector& t, const Vector& y, const Matrix& X, const Matrix& A, const Vector& b,
               const Eigen::RowVectorXd& c, double d)
      : Sampler(t, y), X_(X), A_(A), b_(b), c_(c), d_(d) {}

  double crossing(Eigen::Index k, double level) const override {
    // Illinois (modified regula falsi) on f(τ) = y(t_k + τ) − level, bracketed by the samples.
    double a = 0.0, b = t_(k + 1) - t_(k);
    double fa = y_(k) - level, fb = y_(k + 1) - level;
    if (fa == 0.0) return t_(k);
    if (fb == 0.0) return t_(k + 1);
    if ((fa > 0) == (fb > 0)) return Sampler::crossing(k, level);
    int side = 0;
    for (int it = 0; it < 200 && (b - a) > 1e-15 * (1.0 + t_(k)); ++it) {
      const double c = (a * fb - b * fa) / (fb - fa);
      const double fc = value(k, c).first - level;
      if (fc == 0.0) return t_(k) + c;
      if ((fc > 0) == (fb > 0)) {
        b = c;
        fb = fc;
        if (side == -1) fa /= 2;
        side = -1;
      } else {
        a = c;
        fa = fc;
        if (side == 1) fb /= 2;
        side = 1;
      }
    }
    return t_(k) + (a * std::abs(fb) + b * std::abs(fa)) / (std::abs(fa) + std::abs(fb));
  }

  std::pair<double, double> extremum(Eigen::Index k, double sigma) const override {
    std::pair<double, double> best{t_(k), y_(k)};
    // Search both neighbouring intervals for a root of ẏ with σ·ẏ going from + to −.
    for (Eigen::Index i : {k - 1, k}) {
      if (i < 0 || i + 1 >= size()) continue;
      double a = 0.0, b = t_(i + 1) - t_(i);
      const double ga = sigma * value(i, a).second, gb = sigma * value(i, b).second;
      if (!(ga > 0 && gb < 0)) continue;
      for (int it = 0; it < 200 && (b - a) > 1e-15 * (1.0 + t_(i)); ++it) {
        const double m = 0.5 * (a + b);
        const double gm = sigma * value(i, m).second;
        if (gm > 0) {
          a = m;
        } else {
          b = m;
        }
      }
      const double tau = 0.5 * (a + b);
      const double yv = value(i, tau).first;
      if (sigma * yv > sigma * best.second) best = {t_(i) + tau, yv};
    }
    return best;
  }

 private:
  // {y, ẏ} at t_k + τ.
  std::pair<double, double> value(Eigen::Index k, double tau) const {
    Vector x = X_.col(k);
    if (tau > 0.0) {
      const ZohMaps z = zoh_maps(A_, b_, tau);
      x = z.Phi * X_.col(k) + z.Gamma;
    }
    return {c_.dot(x) + d_, c_.dot(A_ * x + b_)};
  }

  const Matrix& X_;
  const Matrix& A_;
  Vector b_;
  Eigen::RowVectorXd c_;
  double d_;
};

void check_options(const StepInfoOptions& o) {
  if (!(o.settling_band > 0.0 && o.settling_band < 1.0)) {
    throw InputError(fmt::format("the settling band must be a fraction in (0, 1), got {}", o.settling_band));
  }
  if (!(o.rise_low >= 0.0 && o.rise_low < o.rise_high && o.rise_high <= 1.0)) {
    throw InputError(fmt::format(
        "the rise-time limits must satisfy 0 ≤ low < high ≤ 1, got {}, {}", o.rise_low, o.rise_high));
  }
}

// The metrics from samples (times relative to the step at t = 0 ... t_N).
// `asymptotic_peak`: yf is exact (a system), so a maximum at the last sample that has not reached
// |Δ| means the peak is approached as t → ∞.
StepInfo compute(const Sampler& S, double y0, double yf, const StepInfoOptions& o,
                 bool asymptotic_peak) {
  StepInfo r;
  r.y_initial = y0;
  r.y_final = yf;
  const Vector& t = S.t();
  const Vector& y = S.y();
  const Eigen::Index N = S.size();
  const double delta = yf - y0;
  const double scale = std::max({std::abs(yf), std::abs(y0), 1e-300});
  if (!(std::abs(delta) > 1e-12 * scale)) {
    r.notes.push_back(fmt::format(
        "the final value {:.6g} equals the initial value {:.6g}: there is no step, so no step "
        "metric is defined", yf, y0));
    return r;
  }
  const double s = delta > 0 ? 1.0 : -1.0;
  auto level = [&](double f) { return y0 + f * delta; };
  // First time y reaches L(f) at or after sample `from`; index of the first sample at/after it.
  auto reach = [&](double f, Eigen::Index from) -> std::optional<std::pair<double, Eigen::Index>> {
    const double L = level(f);
    for (Eigen::Index k = from; k < N; ++k) {
      if (s * (y(k) - L) >= 0.0) {
        if (k == 0) return std::make_pair(t(k), k);
        return std::make_pair(S.crossing(k - 1, L), k);
      }
    }
    return std::nullopt;
  };
  double ymax_frac = 0.0;  // furthest progress towards yf, as a fraction of Δ
  for (Eigen::Index k = 0; k < N; ++k) ymax_frac = std::max(ymax_frac, s * (y(k) - y0) / std::abs(delta));

  const auto lo = reach(o.rise_low, 0);
  const auto hi = lo ? reach(o.rise_high, lo->second) : std::nullopt;
  if (lo && hi) {
    r.rise_time_s = hi->first - lo->first;
  } else {
    r.notes.push_back(fmt::format(
        "RiseTime: the response never reaches {:g} % of the step (it gets to {:.4g} %)",
        100 * (lo ? o.rise_high : o.rise_low), 100 * ymax_frac));
  }
  if (const auto d = reach(0.5, 0)) {
    r.delay_time_s = d->first;
  } else {
    r.notes.push_back(fmt::format("DelayTime: the response never reaches 50 % of the step (it gets to {:.4g} %)",
                                  100 * ymax_frac));
  }
  if (const auto f = reach(1.0, 0)) {
    r.rise_time_0to100_s = f->first;
  } else {
    r.notes.push_back(fmt::format(
        "RiseTime0to100: the response never reaches the final value (it gets to {:.6g} % of the step)",
        100 * ymax_frac));
  }

  // Settling time: last exit from the band.
  const double band = o.settling_band * std::abs(delta);
  Eigen::Index last_out = -1;
  for (Eigen::Index k = N - 1; k >= 0; --k) {
    if (std::abs(y(k) - yf) > band) {
      last_out = k;
      break;
    }
  }
  if (last_out == N - 1) {
    r.notes.push_back(fmt::format(
        "SettlingTime: the response is still outside the ±{:g} % band at the end (t = {:.6g} s, "
        "|y − yf| = {:.4g} % of the step)",
        100 * o.settling_band, t(N - 1), 100 * std::abs(y(N - 1) - yf) / std::abs(delta)));
  } else if (last_out < 0) {
    r.settling_time_s = t(0);
  } else {
    const double side = y(last_out) > yf ? 1.0 : -1.0;
    r.settling_time_s = S.crossing(last_out, yf + side * band);
  }

  // Settling min / max once risen.
  if (hi) {
    double mn = level(o.rise_high), mx = mn;
    Eigen::Index kmin = -1, kmax = -1;
    for (Eigen::Index k = hi->second; k < N; ++k) {
      if (y(k) < mn) { mn = y(k); kmin = k; }
      if (y(k) > mx) { mx = y(k); kmax = k; }
    }
    if (kmin > 0 && kmin < N - 1) mn = std::min(mn, S.extremum(kmin, -1.0).second);
    if (kmax > 0 && kmax < N - 1) mx = std::max(mx, S.extremum(kmax, 1.0).second);
    // A system's extreme still being approached at the end of the horizon: its limit is yf.
    if (asymptotic_peak && kmin == N - 1 && y(N - 1) > yf) mn = yf;
    if (asymptotic_peak && kmax == N - 1 && y(N - 1) < yf) mx = yf;
    r.settling_min = mn;
    r.settling_max = mx;
  } else {
    r.notes.push_back("SettlingMin/SettlingMax: undefined because the response never rises");
  }

  // Extremum of σ·g over the samples, refined.
  auto extreme = [&](auto&& g, double sigma) {
    Eigen::Index best = 0;
    for (Eigen::Index k = 1; k < N; ++k) {
      if (g(y(k)) > g(y(best))) best = k;
    }
    std::pair<double, double> e{t(best), y(best)};
    if (best > 0 && best < N - 1) {
      const auto refined = S.extremum(best, sigma);
      if (g(refined.second) > g(e.second)) e = refined;
    }
    return std::make_pair(e, best);
  };
  const auto [over, over_k] = extreme([&](double v) { return s * (v - yf); }, s);
  r.overshoot_percent = 100.0 * std::max(0.0, s * (over.second - yf)) / std::abs(delta);
  const auto [under, under_k] = extreme([&](double v) { return -s * (v - y0); }, -s);
  r.undershoot_percent = 100.0 * std::max(0.0, -s * (under.second - y0)) / std::abs(delta);
  (void)over_k;
  (void)under_k;

  Eigen::Index kp = 0;
  for (Eigen::Index k = 1; k < N; ++k) {
    if (std::abs(y(k) - y0) > std::abs(y(kp) - y0)) kp = k;
  }
  if (kp == N - 1 && asymptotic_peak && std::abs(y(kp) - y0) < std::abs(delta)) {
    r.peak = std::abs(delta);
    r.notes.push_back(
        "PeakTime: the peak |yf − y0| is approached asymptotically (t → ∞), so it has no time");
  } else {
    std::pair<double, double> p{t(kp), y(kp)};
    if (kp > 0 && kp < N - 1) {
      const auto refined = S.extremum(kp, y(kp) >= y0 ? 1.0 : -1.0);
      if (std::abs(refined.second - y0) > std::abs(p.second - y0)) p = refined;
    }
    r.peak = std::abs(p.second - y0);
    r.peak_time_s = p.first;
    if (kp == N - 1) r.notes.push_back("PeakTime: the largest |y − y0| is at the last sample");
  }
  return r;
}

bool close(const std::optional<double>& a, const std::optional<double>& b, double rel) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  return std::abs(*a - *b) <= rel * std::max(1.0, std::abs(*b));
}

bool converged(const StepInfo& a, const StepInfo& b, double rel) {
  return close(a.rise_time_s, b.rise_time_s, rel) && close(a.settling_time_s, b.settling_time_s, rel) &&
         close(a.settling_min, b.settling_min, rel) && close(a.settling_max, b.settling_max, rel) &&
         close(a.overshoot_percent, b.overshoot_percent, rel * 100) &&
         close(a.undershoot_percent, b.undershoot_percent, rel * 100) && close(a.peak, b.peak, rel) &&
         close(a.peak_time_s, b.peak_time_s, rel) && close(a.delay_time_s, b.delay_time_s, rel) &&
         close(a.rise_time_0to100_s, b.rise_time_0to100_s, rel);
}

StepInfo all_null(double yf, std::string note) {
  StepInfo r;
  r.y_final = yf;
  r.notes.push_back(std::move(note));
  return r;
}

}  // namespace

StepInfo step_info(const StateSpace& sys, Eigen::Index input, Eigen::Index output,
                   const StepInfoOptions& options) {
  check_options(options);
  if (input < 0 || input >= sys.nu()) {
    throw InputError(fmt::format("input {} does not exist (the system has {} inputs, numbered from 1)",
                                 input + 1, sys.nu()));
  }
  if (output < 0 || output >= sys.ny()) {
    throw InputError(fmt::format("output {} does not exist (the system has {} outputs, numbered from 1)",
                                 output + 1, sys.ny()));
  }
  const double yf = dc_gain(sys)(output, input);
  if (!std::isfinite(yf)) {
    return all_null(std::numeric_limits<double>::quiet_NaN(),
                    "the step response does not converge (the input excites a pole at s = 0 / "
                    "z = 1: an integrating system), so no step metric is defined");
  }
  // A single-input, single-output subsystem.
  const StateSpace siso(sys.A(), sys.B().col(input), sys.C().row(output),
                        sys.D().block(output, input, 1, 1), sys.Ts());
  const auto band = options.settling_band * std::abs(yf);

  // Horizon: double until the response has settled well before the end.
  double tf = time_grid(siso).tail<1>()(0);
  TimeResponse resp;
  try {
    for (int ext = 0;; ++ext) {
      resp = step(siso, 0, TimeGridOptions{.t_final_s = tf, .dt_s = 0.0});
      const Eigen::Index N = resp.t.size();
      // Settled if the last 20 % of the horizon stays in the band.
      bool settled = true;
      for (Eigen::Index k = (8 * N) / 10; k < N && settled; ++k) {
        settled = std::abs(resp.y(0, k) - yf) <= 0.5 * band;
      }
      if (settled || ext >= 12) break;
      tf *= 2.0;
    }
  } catch (const NumericalError&) {
    return all_null(yf, "the step response diverges (unstable system), so no step metric is defined");
  }

  if (sys.is_discrete()) {
    const Vector yv = resp.y.row(0).transpose();
    Sampler S(resp.t, yv);
    StepInfo r = compute(S, 0.0, yf, options, true);
    r.notes.push_back(fmt::format("discrete system: metrics from its samples (Ts = {} s)", sys.Ts()));
    return r;
  }

  // Continuous: halve the step until every metric agrees between two grids.
  const Vector b = siso.B().col(0);
  const Eigen::RowVectorXd c = siso.C().row(0);
  const double d = siso.D()(0, 0);
  auto metrics_on = [&](const TimeResponse& rr) {
    const Vector yv = rr.y.row(0).transpose();
    ExactSampler S(rr.t, yv, rr.x, siso.A(), b, c, d);
    return compute(S, 0.0, yf, options, true);
  };
  StepInfo prev = metrics_on(resp);
  double dt = resp.t.size() > 1 ? resp.t(1) - resp.t(0) : tf;
  constexpr double kRel = 1e-9;
  for (int halving = 0; halving < 6; ++halving) {
    dt /= 2.0;
    if (tf / dt > 4e6) break;
    const TimeResponse finer = step(siso, 0, TimeGridOptions{.t_final_s = tf, .dt_s = dt});
    StepInfo next = metrics_on(finer);
    if (converged(next, prev, kRel)) return next;
    prev = std::move(next);
  }
  prev.notes.push_back(fmt::format(
      "the metrics did not converge to {:g} relative when the time step was halved down to {:g} s",
      kRel, dt));
  return prev;
}

StepInfo step_info(const Eigen::Ref<const Vector>& t_in, const Eigen::Ref<const Vector>& y_in,
                   const DataStepInfoOptions& options) {
  check_options(options.metrics);
  if (t_in.size() != y_in.size()) {
    throw InputError(fmt::format("t has {} samples but y has {}", t_in.size(), y_in.size()));
  }
  require_finite(t_in, "t");
  require_finite(y_in, "y");
  for (Eigen::Index k = 1; k < t_in.size(); ++k) {
    if (!(t_in(k) > t_in(k - 1))) {
      throw InputError(fmt::format(
          "time must be strictly increasing, but sample {} (t = {} s) follows t = {} s", k + 1,
          t_in(k), t_in(k - 1)));
    }
  }
  if (t_in.size() < 2) throw InputError("step metrics need at least 2 samples");
  const double ts = std::isnan(options.step_time_s) ? t_in(0) : options.step_time_s;
  if (!std::isfinite(ts) || ts < t_in(0) || ts >= t_in(t_in.size() - 1)) {
    throw InputError(fmt::format("the step time {} s is outside the record [{}, {}] s", ts, t_in(0),
                                 t_in(t_in.size() - 1)));
  }
  if (!(options.initial_window_s >= 0.0) || !std::isfinite(options.initial_window_s)) {
    throw InputError("the initial window must be ≥ 0 s");
  }
  if (!(options.final_window_fraction > 0.0 && options.final_window_fraction <= 1.0)) {
    throw InputError(fmt::format("the final window must be a fraction in (0, 1], got {}",
                                 options.final_window_fraction));
  }
  // Samples from the step on.
  Eigen::Index first = 0;
  while (first < t_in.size() && t_in(first) < ts) ++first;
  const Eigen::Index N = t_in.size() - first;
  if (N < 2) throw InputError("step metrics need at least 2 samples after the step time");
  const Vector t = t_in.segment(first, N).array() - ts;
  const Vector y = y_in.segment(first, N);

  std::vector<std::string> est;
  double y0;
  if (options.y_initial) {
    y0 = *options.y_initial;
  } else {
    // Last sample at or before the step, or the mean over the window before it.
    Eigen::Index k_at = first < t_in.size() && t_in(first) == ts ? first : std::max<Eigen::Index>(first - 1, 0);
    double sum = 0.0;
    int n = 0;
    for (Eigen::Index k = 0; k <= k_at; ++k) {
      if (t_in(k) >= ts - options.initial_window_s) {
        sum += y_in(k);
        ++n;
      }
    }
    y0 = n > 0 ? sum / n : y_in(k_at);
    est.push_back(n > 1 ? fmt::format("y_initial estimated as the mean of {} samples in the {} s before the step", n,
                                      options.initial_window_s)
                        : "y_initial taken from the sample at the step time");
  }
  double yf;
  if (options.y_final) {
    yf = *options.y_final;
  } else {
    const double t_from = t(N - 1) * (1.0 - options.final_window_fraction);
    double sum = 0.0;
    int n = 0;
    for (Eigen::Index k = 0; k < N; ++k) {
      if (t(k) >= t_from) {
        sum += y(k);
        ++n;
      }
    }
    yf = sum / n;
    est.push_back(fmt::format("y_final estimated as the mean of the last {} samples ({:g} % of the record)", n,
                              100 * options.final_window_fraction));
  }
  Sampler S(t, y);
  StepInfo r = compute(S, y0, yf, options.metrics, false);
  r.notes.insert(r.notes.begin(), est.begin(), est.end());
  return r;
}

}  // namespace quadlab::lti
