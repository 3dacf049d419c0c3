// Runs the real quadlab binary for command-line tests and captures exit code, stdout and stderr.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace quadlab::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
  nlohmann::json json() const { return nlohmann::json::parse(out); }
};

/// Runs `quadlab <args>` through /bin/sh (args are passed verbatim, so quote as in a shell),
/// with `stdin_text` on standard input.
CliResult run_cli(const std::string& args, const std::string& stdin_text = "");

/// Absolute path of a file in the source tree.
std::string source_path(const std::string& relative);

/// The bytes of file `path` (empty if it cannot be read).
std::string read_file(const std::string& path);

/// Writes `text` to `path`, creating its parent directories.
void write_file(const std::string& path, const std::string& text);

/// A fresh temporary directory for the current test.
std::string temp_dir();

/// Text replacements (from, to), each applied to the first occurrence.
using TextEdits = std::vector<std::pair<std::string, std::string>>;

/// `text` with every edit applied once; a `from` that is missing fails the current test.
std::string edited(std::string text, const TextEdits& edits);

/// Edits that shorten the bundled hover study (examples/hover-6dof/study.yaml) to a few seconds of
/// CLI test time: shorter steps, ramps, sines and trajectories, three channels, one sweep point.
const TextEdits& short_hover_study_edits();

}  // namespace quadlab::testing
