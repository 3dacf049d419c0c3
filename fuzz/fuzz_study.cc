// libFuzzer target for the study loader: the input is a study file (YAML text), checked with
// studies::check_study_file — the path `quadlab run` and `quadlab check` take before any design or
// simulation: YAML parse (duplicate keys, positions), dispatch on `study:`, each study's loader
// (types, units, ranges, unknown keys) and the data files it names.
//
// The file is written to a private temporary directory that also holds small copies of the rig
// study's data files (thrust_motor4.csv, thrust_motor2.csv, synthetic_log.tsv cut to 300 lines),
// so that the seeds made from examples/rig-1dof/study.yaml reach the table reader too.
// Standard input is /dev/null, so a file naming /dev/stdin cannot block.
//
// Invariants beyond "no crash, no sanitizer report, no hang": only quadlab::InputError escapes,
// and its message starts with the study file's name (every message says where).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "quadlab/core/error.h"
#include "quadlab/studies/registry.h"

#ifndef QUADLAB_FUZZ_SOURCE_DIR
#error "QUADLAB_FUZZ_SOURCE_DIR (the repository root) must be defined by fuzz/CMakeLists.txt"
#endif

namespace fs = std::filesystem;

namespace {

std::string g_dir;    // the temporary directory
std::string g_study;  // g_dir + "/study.yaml"

void check(bool ok, const char* what, const std::string& detail = "") {
  if (!ok) {
    std::fprintf(stderr, "fuzz_study: invariant violated: %s\n%s\n", what, detail.c_str());
    std::abort();
  }
}

void copy_head(const fs::path& from, const fs::path& to, int max_lines) {
  std::ifstream in(from, std::ios::binary);
  std::ofstream out(to, std::ios::binary);
  std::string line;
  for (int i = 0; i < max_lines && std::getline(in, line); ++i) out << line << '\n';
  check(static_cast<bool>(out), "cannot prepare the data files", to.string());
}

void remove_dir() {
  std::error_code ec;
  if (!g_dir.empty()) fs::remove_all(g_dir, ec);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (!std::freopen("/dev/null", "r", stdin)) std::abort();
  std::string tmpl = (fs::temp_directory_path() / "quadlab_fuzz_study_XXXXXX").string();
  check(::mkdtemp(tmpl.data()) != nullptr, "mkdtemp failed");
  g_dir = tmpl;
  g_study = g_dir + "/study.yaml";
  const fs::path rig = fs::path(QUADLAB_FUZZ_SOURCE_DIR) / "examples/rig-1dof";
  copy_head(rig / "thrust_motor4.csv", fs::path(g_dir) / "thrust_motor4.csv", 1000);
  copy_head(rig / "thrust_motor2.csv", fs::path(g_dir) / "thrust_motor2.csv", 1000);
  copy_head(rig / "synthetic_log.tsv", fs::path(g_dir) / "synthetic_log.tsv", 300);
  std::atexit(remove_dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(g_study, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    check(static_cast<bool>(out), "cannot write the study file");
  }
  try {
    const quadlab::studies::StudyCheck c = quadlab::studies::check_study_file(g_study);
    check(c.study == "rig-1dof" || c.study == "hover-6dof", "unknown study accepted", c.study);
    check(c.seeds.is_object(), "seeds not an object");
  } catch (const quadlab::InputError& e) {
    const std::string m = e.what();
    check(m.rfind(g_study, 0) == 0, "message does not start with the file name", m);
  }
  return 0;
}
