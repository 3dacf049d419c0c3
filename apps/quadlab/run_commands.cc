// `quadlab run STUDY.yaml --out DIR`: runs a whole study (dispatch on its `study:` key through
// studies::registered_studies()), and `quadlab rig-log` which writes the rig study's synthetic log.
#include <fmt/format.h>

#include "command.h"
#include "quadlab/io/output.h"
#include "quadlab/studies/registry.h"
#include "quadlab/studies/rig_1dof.h"

namespace quadlab::cli {
namespace {

void register_run(CLI::App& app, GlobalOptions&) {
  static std::string study, out_dir, log_out;
  std::string known;
  for (const auto& e : studies::registered_studies()) {
    known += fmt::format("\n  {:<12} {}", e.name, e.description);
  }
  auto* run = app.add_subcommand(
      "run", "Run a study file end to end and write DIR/results.json plus its time series. "
             "Studies (the file's `study:` key):" + known);
  run->add_option("study", study, "Study file (YAML)")->required();
  run->add_option("--out", out_dir, "Output directory (created if missing)")->required();
  set_action(run, [] {
    // Everything is computed first; files are written only if the whole study succeeded.
    const studies::StudyOutput o = studies::run_study_file(study);
    studies::write_study_output(o, out_dir);
    Json files = Json::array();
    files.push_back("results.json");
    for (const auto& f : o.files) files.push_back(f.first);
    return Json{{"study", o.results.value("study", "")}, {"out", out_dir}, {"files", files}};
  });

  auto* rig_log = app.add_subcommand(
      "rig-log", "Write the rig-1dof study's SYNTHETIC experiment log (firmware serial format) "
                 "made by the simulator, as shipped in examples/rig-1dof/");
  rig_log->add_option("study", study, "rig-1dof study file")->required();
  rig_log->add_option("--out", log_out, "Log file to write")->required();
  set_action(rig_log, [] {
    const auto root = io::ConfigNode::load_file(study);
    const auto s = studies::load_rig_1dof(root);
    const std::string text = studies::make_synthetic_log(s);
    io::write_file_atomic(log_out, text);
    return Json{{"out", log_out}, {"synthetic", true}};
  });
}

}  // namespace

QUADLAB_REGISTER_COMMANDS(70, register_run);

}  // namespace quadlab::cli
