// `quadlab report ...`: the study reports' index (the reports themselves are written by the
// studies, see include/quadlab/report/html_report.h).
#include "command.h"
#include "quadlab/report/html_report.h"

namespace quadlab::cli {
namespace {

void register_report(CLI::App& app, GlobalOptions&) {
  auto* report = app.add_subcommand("report", "Study reports: the index page linking them");
  report->require_subcommand(1);
  static std::string out;  // options outlive registration: CLI11 binds by reference

  auto* index = report->add_subcommand(
      "index", "Write DIR/index.html linking every DIR/*/report.html (title and summary of each)");
  index->add_option("--out", out, "Output directory of the studies (e.g. out)")->required();
  set_action(index, [] {
    const auto entries = report::write_index(out);
    Json reports = Json::array();
    for (const auto& e : entries) {
      reports.push_back(Json{{"name", e.name}, {"title", e.title}, {"summary", e.summary}, {"href", e.href}});
    }
    return Json{{"index", (std::filesystem::path(out) / "index.html").string()},
                {"count", entries.size()},
                {"reports", reports}};
  });
}

}  // namespace

QUADLAB_REGISTER_COMMANDS(95, register_report);

}  // namespace quadlab::cli
