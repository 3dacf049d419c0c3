// `quadlab check`: the study's validation (registry.cc) plus its designs and their design-time
// guard rails. Separate from registry.cc so that the fuzz build of the loaders (fuzz/CMakeLists.txt
// links registry.cc and the config loaders only) needs no design code.
#include <fmt/format.h>

#include <stdexcept>

#include "quadlab/studies/hover_6dof.h"
#include "quadlab/studies/hover_6dof_guard_rails.h"
#include "quadlab/studies/registry.h"
#include "quadlab/studies/rig_1dof.h"

namespace quadlab::studies {

StudyCheck check_study_file_with_designs(const std::string& path) {
  const io::ConfigNode root = io::ConfigNode::load_file(path);
  StudyCheck c = check_study(root);
  StudyWarnings w;
  if (c.study == "rig-1dof") {
    w = check_rig_1dof_designs(load_rig_1dof(root));
  } else if (c.study == "hover-6dof") {
    w = check_hover_6dof_designs(load_hover_6dof(root));
  } else {
    // A study added to the registry without its design checks here: a programming error.
    throw std::logic_error(fmt::format("check: no design checks for study '{}'", c.study));
  }
  c.warnings = w.warnings_json();
  c.guard_rails_checked = w.checked_json();
  return c;
}

}  // namespace quadlab::studies
