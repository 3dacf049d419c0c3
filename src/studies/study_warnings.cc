#include "quadlab/studies/study_warnings.h"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "quadlab/report/html_report.h"

namespace quadlab::studies {
namespace {

io::Json or_null(const std::string& s) { return s.empty() ? io::Json(nullptr) : io::Json(s); }

std::string cell(const io::Json& j) {
  if (j.is_null()) return "—";
  if (j.is_string()) return j.get<std::string>();
  return fmt::format("{:.4g}", j.get<double>());
}

}  // namespace

void StudyWarnings::add(const std::string& check, const std::vector<design::GuardRailWarning>& found,
                        const std::string& design, const std::string& scenario) {
  checked_.push_back({{"check", check}, {"design", design}, {"scenario", or_null(scenario)}});
  for (const auto& w : found) {
    warnings_.push_back({{"code", design::to_string(w.code)},
                         {"message", w.message},
                         {"value", io::number_or_null(w.value)},
                         {"threshold", io::number_or_null(w.threshold)},
                         {"design", design},
                         {"scenario", or_null(scenario)}});
  }
}

double clipped_fraction(const Vector& a, const Vector& b, double lo, double hi) {
  const Eigen::Index n = std::min(a.size(), b.size());
  if (n == 0) return 0.0;
  Eigen::Index clipped = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (a(k) < lo || a(k) > hi || b(k) < lo || b(k) > hi) ++clipped;
  }
  return static_cast<double>(clipped) / static_cast<double>(n);
}

void add_warnings_section(report::HtmlReport& r, const io::Json& warnings, const io::Json& checked) {
  r.heading("Warnings (numerical guard rails)");
  std::set<std::string> designs;
  for (const auto& c : checked) designs.insert(c.at("design").get<std::string>());
  const std::string ran = fmt::format(
      "{} checks ran on {} designs and their scenarios: controllability of the design model, "
      "Riccati conditioning of LQR/LQI designs, Tustin sample time against the Nyquist limit, "
      "controller sample time against the designed poles, and saturation in scenarios that claim "
      "a linear spec (thresholds in docs/robustness.md).",
      checked.size(), designs.size());
  if (warnings.empty()) {
    r.paragraph("Warnings: none. " + ran);
    return;
  }
  r.paragraph(fmt::format("{} warning{}. {}", warnings.size(), warnings.size() == 1 ? "" : "s", ran));
  report::Table t{"Guard-rail warnings (also in results.json: warnings)",
                  {"code", "design", "scenario", "value", "threshold", "message"},
                  {}};
  for (const auto& w : warnings) {
    t.rows.push_back({w.at("code").get<std::string>(), w.at("design").get<std::string>(), cell(w.at("scenario")),
                      cell(w.at("value")), cell(w.at("threshold")), w.at("message").get<std::string>()});
    r.warning(fmt::format("Guard rail {} ({}{}): {}", w.at("code").get<std::string>(),
                          w.at("design").get<std::string>(),
                          w.at("scenario").is_null() ? "" : ", " + w.at("scenario").get<std::string>(),
                          w.at("message").get<std::string>()));
  }
  t.numeric_right_aligned = false;
  r.table(t);
}

}  // namespace quadlab::studies
