// The `warnings` of a study's results.json and report (issue 9, "Numerical guard rails"): every
// guard-rail finding (design/guard_rails.h) of the designs a study computes and the scenarios it
// simulates, with the design and scenario it is about, and the list of checks that ran (so that
// "no warnings" can be told apart from "nothing was checked"). Deterministic: the order is the
// order the study adds them, so rerunning a study gives the same bytes.
#pragma once

#include <string>
#include <vector>

#include "quadlab/core/types.h"
#include "quadlab/design/guard_rails.h"
#include "quadlab/io/json.h"

namespace quadlab::report {
class HtmlReport;
}

namespace quadlab::studies {

/// Collects the guard-rail warnings of one study run.
class StudyWarnings {
 public:
  /// Records that check `check` (e.g. "controllability") ran for `design` (and `scenario`, empty
  /// when the check is about the design alone) and adds what it found (`found` may be empty).
  void add(const std::string& check, const std::vector<design::GuardRailWarning>& found,
           const std::string& design, const std::string& scenario = {});
  /// Number of warnings added so far.
  std::size_t size() const { return warnings_.size(); }
  /// results.json's `warnings`: an array of {code, message, value, threshold, design, scenario}
  /// in the order added (value and threshold null when not finite, scenario null when empty).
  io::Json warnings_json() const { return warnings_; }
  /// results.json's `guard_rails_checked`: an array of {design, scenario, check} for every check
  /// that ran, in the order run (scenario null when empty).
  io::Json checked_json() const { return checked_; }

 private:
  io::Json warnings_ = io::Json::array();
  io::Json checked_ = io::Json::array();
};

/// Fraction ∈ [0, 1] of the samples k in which command a(k) or b(k) lies outside [lo, hi] (the
/// actuator limit clipped it). a and b have the same length; 0 for empty vectors.
double clipped_fraction(const Vector& a, const Vector& b, double lo, double hi);

/// Adds a "Warnings (numerical guard rails)" section to `report`: a table of `warnings` (as
/// StudyWarnings::warnings_json) or the word "none", followed by the number of checks that ran
/// (`checked`, as StudyWarnings::checked_json). Every warning is also put into the report's
/// warnings box at the top.
void add_warnings_section(report::HtmlReport& report, const io::Json& warnings, const io::Json& checked);

}  // namespace quadlab::studies
