/// \file
/// A progress indicator for long runs (simulations that take more than a moment of wall time):
/// one self-overwriting line on standard error when it is a terminal, nothing otherwise, so that
/// logs, pipes and CI output stay clean.
///
/// ~~~
///     report::Progress progress("simulating helix", t_end_s);
///     for (...) { ...; progress.update(t_s); }
///     progress.finish();   // also done by the destructor
/// ~~~
///
/// The line reads "simulating helix [##########··········]  50 %  1.2 s, about 1.2 s left" and
/// is redrawn at most every `min_interval_s`; it first appears only after `show_after_s`, so short
/// runs print nothing even on a terminal.
#pragma once

#include <chrono>
#include <string>

namespace quadlab::report {

/// When the indicator is drawn.
enum class ProgressMode {
  kAuto,    ///< if the file descriptor is a terminal (isatty) and $QUADLAB_NO_PROGRESS is unset
  kAlways,  ///< always (tests, or a caller that knows better)
  kNever,   ///< never
};

/// Where and how often Progress draws.
struct ProgressOptions {
  ProgressMode mode = ProgressMode::kAuto;  ///< whether to draw at all
  int fd = 2;                   ///< where to draw (2 = standard error)
  double show_after_s = 1.0;    ///< nothing is drawn before this much wall time has passed [s]
  double min_interval_s = 0.1;  ///< minimum wall time between two redraws [s]
  int bar_width = 24;           ///< characters of the bar
};

/// A progress line from 0 to `total` (any unit: simulated seconds, steps, cases). Not
/// thread-safe: update it from one thread.
class Progress {
 public:
  /// `label` names the work; `total` > 0 is the amount that means done (a non-positive or
  /// non-finite total shows only the elapsed time).
  Progress(std::string label, double total, ProgressOptions options = {});
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Reports that `done` of `total` is finished (clamped to [0, total]); redraws if due.
  void update(double done);
  /// Draws the final state and ends the line (only if anything was drawn). Idempotent.
  void finish();
  /// Whether this indicator draws at all (mode, isatty).
  bool enabled() const { return enabled_; }
  /// The text of the line for a given state (no terminal control characters); for tests.
  std::string line(double done, double elapsed_s) const;

 private:
  void draw(double done, bool final);

  std::string label_;
  double total_;
  ProgressOptions opt_;
  bool enabled_ = false;
  bool drawn_ = false;
  bool finished_ = false;
  double last_done_ = 0.0;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace quadlab::report
