// `quadlab analyze ...`: analysis of logged or simulated time series.
#include <fmt/format.h>

#include "command.h"
#include "quadlab/core/error.h"
#include "quadlab/io/table.h"
#include "quadlab/lti/fit.h"

namespace quadlab::cli {
namespace {

struct AnalyzeOptions {
  std::string data;
  std::string measured;
  std::string model;
};
AnalyzeOptions& opt() {
  static AnalyzeOptions o;
  return o;
}

void register_analyze(CLI::App& app, GlobalOptions&) {
  auto* analyze = app.add_subcommand("analyze", "Analysis of time series (fit between measured and model)");
  analyze->require_subcommand(1);
  auto& o = opt();

  auto* fit = analyze->add_subcommand(
      "fit",
      "Goodness of fit of a model column to a measured column: fit_percent = 100·(1 − ‖y − ŷ‖/‖y − "
      "mean(y)‖) (MATLAB compare), mae and rmse in the units of the columns");
  fit->add_option("--data", o.data, "CSV/TSV file")->required();
  fit->add_option("--measured", o.measured, "Measured column y (header name or 1-based number)")->required();
  fit->add_option("--model", o.model, "Model column ŷ (header name or 1-based number)")->required();
  set_action(fit, [] {
    const auto table = io::read_table(opt().data);
    const Vector y = table.column(opt().measured);
    const Vector yh = table.column(opt().model);
    try {
      const auto f = lti::fit_metrics(y, yh);
      Json j{{"fit_percent", f.fit_percent ? io::number_or_null(*f.fit_percent) : Json(nullptr)},
             {"mae", f.mae},
             {"rmse", f.rmse},
             {"mae_percent_of_mean_abs",
              f.mae_percent_of_mean_abs ? io::number_or_null(*f.mae_percent_of_mean_abs) : Json(nullptr)},
             {"samples", f.samples}};
      Json notes = Json::array();
      if (!f.note.empty()) notes.push_back(f.note);
      for (const auto& w : table.warnings) notes.push_back(w);
      if (!notes.empty()) j["notes"] = notes;
      return j;
    } catch (const InputError& e) {
      throw with_context(e, table.source);
    }
  });
}

}  // namespace

QUADLAB_REGISTER_COMMANDS(80, register_analyze);

}  // namespace quadlab::cli
