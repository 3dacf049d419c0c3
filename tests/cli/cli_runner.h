// Runs the real quadlab binary for command-line tests and captures exit code, stdout and stderr.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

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

}  // namespace quadlab::testing
