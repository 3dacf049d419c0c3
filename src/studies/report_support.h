// Internal helpers shared by the studies' report builders (rig_1dof_report.cc,
// hover_6dof_report.cc): figures are rendered in a private temporary directory and read back, so
// nothing is written under the output directory until the whole study has succeeded.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "quadlab/core/error.h"

namespace quadlab::studies::detail {

/// The bytes of file `p` (empty if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A private temporary directory (mkdtemp, named `<prefix>-XXXXXX`) removed on scope exit.
struct TempDir {
  std::filesystem::path path;  ///< the directory
  explicit TempDir(const std::string& prefix) {
    std::string tmpl = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
      throw NumericalError("cannot create a temporary directory for the report");
    }
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

}  // namespace quadlab::studies::detail
