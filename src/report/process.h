// Running an external program (gnuplot) without pipes: stdin from /dev/null, stdout and stderr to
// files, a wall-clock timeout after which the child is killed. Private to src/report.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace quadlab::report::detail {

struct ProcessResult {
  bool started = false;   ///< false: the program could not be executed (see start_error)
  std::string start_error;  ///< strerror of the failed exec (e.g. "No such file or directory")
  bool timed_out = false;   ///< killed after the timeout
  int exit_code = -1;       ///< exit status, or 128 + signal number if killed by a signal
  std::string out;          ///< what it wrote on stdout (first 64 KiB)
  std::string err;          ///< what it wrote on stderr (first 64 KiB)
};

/// Runs argv[0] (looked up on PATH if it has no '/') with arguments argv[1..], waits at most
/// `timeout_s` seconds, and returns what happened. `scratch_dir` receives the stdout/stderr files.
/// Never throws for a failure of the child; throws NumericalError only if the process cannot be
/// managed at all (spawn machinery fails for a reason other than exec).
ProcessResult run_process(const std::vector<std::string>& argv, double timeout_s,
                          const std::filesystem::path& scratch_dir);

/// A private temporary directory (mkdtemp under the system temp dir), removed with its content
/// when the object is destroyed.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Reads a whole file as bytes; throws NumericalError naming it if it cannot be read.
std::string read_file_bytes(const std::filesystem::path& path);

}  // namespace quadlab::report::detail
