// fuzz_study only validates study files (studies::check_study_file), so its build links the
// loaders and the registry but not the design, simulation and report code the runners need. The
// registry's table still names the runners; these definitions take their place in the fuzz build
// only and abort, so that a check that ever started running a study would be reported as a
// finding ("check must not run the study").
#include <cstdio>
#include <cstdlib>

#include "quadlab/studies/hover_6dof.h"
#include "quadlab/studies/rig_1dof.h"

namespace quadlab::studies {

StudyOutput run_rig_1dof(const io::ConfigNode&) {
  std::fprintf(stderr, "fuzz_study: check_study ran the rig-1dof study\n");
  std::abort();
}

StudyOutput run_hover_6dof(const io::ConfigNode&) {
  std::fprintf(stderr, "fuzz_study: check_study ran the hover-6dof study\n");
  std::abort();
}

}  // namespace quadlab::studies
