// Studies: one YAML file that carries a whole thesis workflow, run by `quadlab run FILE --out DIR`.
//
// The file's top-level `study:` key names the study; `run_study_file` dispatches on it through the
// table `registered_studies()` (src/studies/registry.cc — add a row there for a new study). Each
// study's runner validates the whole file and computes everything first, returning the results
// and the files to write; only when all of it succeeded are the files written (each through
// io::write_file_atomic), so a failing study never leaves partial results.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "quadlab/io/config.h"
#include "quadlab/io/json.h"

namespace quadlab::studies {

/// What a study produced: results.json content and other files (relative path → content).
struct StudyOutput {
  io::Json results;
  std::vector<std::pair<std::string, std::string>> files;
};

/// Runs a study from its parsed file (the root node). Throws InputError (bad file or data) or
/// NumericalError.
using StudyRunner = StudyOutput (*)(const io::ConfigNode& root);

struct StudyEntry {
  const char* name;         ///< value of the `study:` key, e.g. "rig-1dof"
  const char* description;  ///< one line for --help and error messages
  StudyRunner run;
};

/// The table of known studies.
const std::vector<StudyEntry>& registered_studies();

/// Loads `path`, reads `study:` (an unknown name is an InputError at its line listing the known
/// studies with a suggestion), runs it and returns its output without writing anything.
StudyOutput run_study_file(const std::string& path);

/// Writes results.json (indented) and every file of `out` under `dir` (created if missing), each
/// atomically. Throws InputError if a file cannot be written.
void write_study_output(const StudyOutput& out, const std::filesystem::path& dir);

}  // namespace quadlab::studies
