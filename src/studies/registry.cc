#include "quadlab/studies/registry.h"

#include "quadlab/core/error.h"
#include "quadlab/io/output.h"
#include "quadlab/studies/hover_6dof.h"
#include "quadlab/studies/rig_1dof.h"

namespace quadlab::studies {

const std::vector<StudyEntry>& registered_studies() {
  // One row per study. Keep the runner's library code in src/studies/<name>*.cc.
  static const std::vector<StudyEntry> table = {
      {"rig-1dof",
       "thesis 000: 1-DOF rig — identification, model, pole placement, discretization, "
       "sampled-data simulation, controller comparison, validation against a log",
       &run_rig_1dof},
      {"hover-6dof",
       "thesis 001: 6-DOF quadrotor — linearization at hover, three LQR loops with integral "
       "action, step/ramp/sine scenarios, requirements, cascade, trajectories, validity",
       &run_hover_6dof},
  };
  return table;
}

StudyOutput run_study_file(const std::string& path) {
  const io::ConfigNode root = io::ConfigNode::load_file(path);
  std::vector<std::string> names;
  for (const auto& e : registered_studies()) names.emplace_back(e.name);
  if (!root.has("study")) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw InputError(root.where() + ": the study file needs a top-level 'study:' key (one of " +
                     known + ")");
  }
  const std::size_t i = root.at("study").choice_index(names);
  return registered_studies()[i].run(root);
}

void write_study_output(const StudyOutput& out, const std::filesystem::path& dir) {
  for (const auto& [name, content] : out.files) io::write_file_atomic(dir / name, content);
  io::write_file_atomic(dir / "results.json", out.results.dump(2) + "\n");
}

}  // namespace quadlab::studies
