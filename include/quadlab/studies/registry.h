// Studies: one YAML file that carries a whole thesis workflow, run by `quadlab run FILE --out DIR`.
//
// The file's top-level `study:` key names the study; `run_study_file` dispatches on it through the
// table `registered_studies()` (src/studies/registry.cc — add a row there for a new study). Each
// study's runner validates the whole file and computes everything first, returning the results
// and the files to write; only when all of it succeeded are the files written, so a failing study
// never leaves partial results and never touches a previous run's outputs.
//
// Reproducibility (issue 9): results.json gets a `provenance` object — quadlab version (git
// describe at build time), SHA-256 of the study file and of every data file it reads, the seeds
// of the study's random-number generators and the platform (compiler, OS, architecture) — and
// nothing that changes from one run to the next (no wall-clock time, no output directory), so
// running the same study twice with the same build gives a byte-identical results.json.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "quadlab/io/config.h"
#include "quadlab/io/json.h"

namespace quadlab::studies {

/// What a study produced: results.json content and other files (relative path → content).
struct StudyOutput {
  io::Json results;                                       ///< becomes DIR/results.json
  std::vector<std::pair<std::string, std::string>> files; ///< relative path → content
  /// Files the study read (the study file first, then its data files), as opened. Filled by
  /// run_study_file; write_study_output refuses to overwrite any of them.
  std::vector<std::string> inputs;
};

/// What checking a study file found without running it (see check_study).
struct StudyCheck {
  std::string study;  ///< the `study:` name, e.g. "rig-1dof"
  /// Data files the study reads besides the study file: (dotted field, path as opened).
  std::vector<std::pair<std::string, std::string>> data_files;
  /// Seeds of the study's random-number generators, {dotted field: seed}, defaults included;
  /// an empty object for a deterministic study.
  io::Json seeds = io::Json::object();
  /// Design-time guard-rail warnings (controllability, Riccati conditioning, controller sample
  /// time; as results.json's `warnings`, see study_warnings.h); filled by
  /// check_study_file_with_designs only (the designs are computed, the simulations are not).
  io::Json warnings = io::Json::array();
  /// The design-time checks that ran (as results.json's `guard_rails_checked`).
  io::Json guard_rails_checked = io::Json::array();
};

/// Runs a study from its parsed file (the root node). Throws InputError (bad file or data) or
/// NumericalError.
using StudyRunner = StudyOutput (*)(const io::ConfigNode& root);

/// Loads and validates a study from its parsed file (every field and weight, every data file it
/// names through the readers the run uses) without running any design or simulation. Throws
/// InputError like the runner would.
using StudyChecker = StudyCheck (*)(const io::ConfigNode& root);

/// One row of the study table.
struct StudyEntry {
  const char* name;         ///< value of the `study:` key, e.g. "rig-1dof"
  const char* description;  ///< one line for --help and error messages
  StudyRunner run;          ///< validates and runs the whole study
  StudyChecker check;       ///< validates only (fast; used by `quadlab check` and the fuzzer)
};

/// The table of known studies.
const std::vector<StudyEntry>& registered_studies();

/// The table row named by the root's `study:` key. Throws InputError at the file position if
/// the key is missing or names no known study (with the list of known studies and a suggestion).
const StudyEntry& study_entry(const io::ConfigNode& root);

/// Validates a parsed study file without running it: dispatch on `study:`, the study's loader
/// (types, units, ranges, unknown keys, weights) and every data file through the reader the run
/// uses. Throws InputError. (The fuzz target fuzz_study calls this; it links no design code.)
StudyCheck check_study(const io::ConfigNode& root);

/// Loads `path` and checks it (check_study). Throws InputError.
StudyCheck check_study_file(const std::string& path);

/// What `quadlab check` runs: check_study_file, then every design the study computes with its
/// design-time guard rails (check_rig_1dof_designs, check_hover_6dof_designs) into `warnings`
/// and `guard_rails_checked` — everything a run does before its simulations. Throws InputError
/// as check_study_file and for data that give no usable design, NumericalError for a design
/// that fails (as the run would). Defined in registry_check.cc (kept out of the fuzz build).
StudyCheck check_study_file_with_designs(const std::string& path);

/// Loads `path`, reads `study:` (an unknown name is an InputError at its line listing the known
/// studies with a suggestion), runs it and returns its output without writing anything.
/// `results` gets a `provenance` object (see the file comment and study_provenance) and `inputs`
/// lists the study file and its data files.
StudyOutput run_study_file(const std::string& path);

/// The `provenance` object recorded in results.json for the study file `path`:
/// {quadlab_version, git_describe, study: {file, sha256}, data_files: [{field, file, sha256}],
/// seeds, platform: {compiler, os, arch, build}}. Data file names are relative to the study
/// file's directory when they lie below it. Throws InputError if a file cannot be read.
io::Json study_provenance(const std::string& path, const StudyCheck& check);

/// SHA-256 (FIPS 180-4) of `bytes` as 64 lowercase hexadecimal digits.
std::string sha256_hex(std::string_view bytes);

/// Refuses (InputError, CLI exit 2) an output directory `dir` that would make any of `names`
/// (paths relative to `dir`) the same file as one of `inputs`, or that is itself an existing
/// non-directory. Compares canonical paths (symbolic links and "..", resolved) and,
/// for existing files, file identity.
void check_outputs_do_not_overwrite_inputs(const std::vector<std::string>& inputs,
                                           const std::filesystem::path& dir,
                                           const std::vector<std::string>& names);

/// Writes results.json (indented) and every file of `out` under `dir` (created if missing).
/// First refuses outputs that would overwrite one of `out.inputs`
/// (check_outputs_do_not_overwrite_inputs); then writes every file to a staging directory inside
/// `dir` and only when all were written renames them into place (results.json last), so that a
/// write failure leaves the previous outputs as they were. Throws InputError if a file cannot
/// be written (naming it, and saying the previous outputs were left in place).
void write_study_output(const StudyOutput& out, const std::filesystem::path& dir);

}  // namespace quadlab::studies
