// `quadlab run STUDY.yaml --out DIR`: runs a whole study (dispatch on its `study:` key through
// studies::registered_studies()); `quadlab check STUDY.yaml` validates one without running it;
// `quadlab rig-log` writes the rig study's synthetic log.
#include <fmt/format.h>

#include <filesystem>

#include "command.h"
#include "quadlab/core/error.h"
#include "quadlab/io/output.h"
#include "quadlab/studies/registry.h"
#include "quadlab/studies/rig_1dof.h"

namespace quadlab::cli {
namespace {

// What a failed run tells the user about DIR: nothing in it was touched.
std::string untouched(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(fs::path(dir) / "results.json", ec)) {
    return fmt::format("the run failed; nothing was written: the previous outputs in {} are unchanged", dir);
  }
  return fmt::format("the run failed; nothing was written to {}", dir);
}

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
    // Everything is computed first; files are written only if the whole study succeeded, and an
    // output that would overwrite an input is refused before anything runs.
    studies::StudyOutput o;
    try {
      const studies::StudyCheck c = studies::check_study_file(study);
      std::vector<std::string> inputs = {study};
      for (const auto& f : c.data_files) inputs.push_back(f.second);
      studies::check_outputs_do_not_overwrite_inputs(inputs, out_dir, {"results.json"});
      o = studies::run_study_file(study);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}\n  ({})", e.what(), untouched(out_dir)));
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("{}\n  ({})", e.what(), untouched(out_dir)));
    }
    studies::write_study_output(o, out_dir);
    Json files = Json::array();
    files.push_back("results.json");
    for (const auto& f : o.files) files.push_back(f.first);
    return Json{{"study", o.results.value("study", "")}, {"out", out_dir}, {"files", files}};
  });

  auto* check = app.add_subcommand(
      "check", "Validate everything a run would read without running its simulations: every "
               "field, unit and weight, every data file through the run's readers, and the "
               "designs with their design-time guard rails. Exit 0 with the study name, data "
               "files, seeds and warnings; exit 2 with file:line:column (1 if a design fails)");
  check->add_option("study", study, "Study file (YAML)")->required();
  set_action(check, [] {
    const studies::StudyCheck c = studies::check_study_file_with_designs(study);
    Json data = Json::array();
    for (const auto& [field, file] : c.data_files) data.push_back({{"field", field}, {"file", file}});
    return Json{{"study", c.study},          {"valid", true},
                {"data_files", data},        {"seeds", c.seeds},
                {"warnings", c.warnings},    {"guard_rails_checked", c.guard_rails_checked}};
  });

  auto* rig_log = app.add_subcommand(
      "rig-log", "Write the rig-1dof study's SYNTHETIC experiment log (firmware serial format) "
                 "made by the simulator, as shipped in examples/rig-1dof/");
  rig_log->add_option("study", study, "rig-1dof study file")->required();
  rig_log->add_option("--out", log_out, "Log file to write")->required();
  set_action(rig_log, [] {
    const auto root = io::ConfigNode::load_file(study);
    const auto s = studies::load_rig_1dof(root);
    // The log may replace the one the study names (that is how it is regenerated), but never the
    // study file or the thrust data.
    const std::filesystem::path out(log_out);
    studies::check_outputs_do_not_overwrite_inputs({study, s.motor4.file, s.motor2.file},
                                                   out.has_parent_path() ? out.parent_path() : ".",
                                                   {out.filename().string()});
    const std::string text = studies::make_synthetic_log(s);
    io::write_file_atomic(log_out, text);
    return Json{{"out", log_out}, {"synthetic", true}};
  });
}

}  // namespace

QUADLAB_REGISTER_COMMANDS(70, register_run);

}  // namespace quadlab::cli
