#include "cli/cli_runner.h"

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace quadlab::testing {
std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const std::string& path, const std::string& text) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string temp_dir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "quadlab_cli_XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

std::string source_path(const std::string& relative) {
  return std::string(QUADLAB_SOURCE_DIR) + "/" + relative;
}

CliResult run_cli(const std::string& args, const std::string& stdin_text) {
  const std::string dir = temp_dir();
  const std::string in = dir + "/stdin", out = dir + "/stdout", err = dir + "/stderr";
  {
    std::ofstream f(in, std::ios::binary);
    f << stdin_text;
  }
  const std::string cmd = std::string("'") + QUADLAB_BINARY + "' " + args + " <'" + in + "' >'" +
                          out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_file(out);
  r.err = read_file(err);
  std::filesystem::remove_all(dir);
  return r;
}

std::string edited(std::string text, const TextEdits& edits) {
  for (const auto& [from, to] : edits) {
    const auto p = text.find(from);
    if (p == std::string::npos) {
      ADD_FAILURE() << "test setup: '" << from << "' not found";
    } else {
      text.replace(p, from.size(), to);
    }
  }
  return text;
}

const TextEdits& short_hover_study_edits() {
  static const TextEdits edits = {
      {"step_duration_s: 10", "step_duration_s: 5"},
      {"ramp_duration_s: 20", "ramp_duration_s: 12"},
      {"sine_periods: 20", "sine_periods: 6"},
      {"channels: [phi, theta, psi, x, y, z]", "channels: [phi, x, z]"},
      {"circle_duration_s: 120", "circle_duration_s: 1"},
      {"helix_duration_s: 120", "helix_duration_s: 1"},
      {"complex_helix_duration_s: 250", "complex_helix_duration_s: 1"},
      {"angles_deg: [1, 5, 10, 20, 30, 45, 60]", "angles_deg: [10]"},
      {"positions_m: [0.1, 0.5, 1, 2, 5, 10]", "positions_m: [1]"}};
  return edits;
}

}  // namespace quadlab::testing
