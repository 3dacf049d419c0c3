// The sketch templates (firmware/sketch/*) and the embedded headers
// (embedded/quadlab_embedded/*.h), compiled into the library by firmware/firmware.cmake.
#pragma once

#include <string_view>
#include <vector>

namespace quadlab::firmware {

struct TemplateFile {
  std::string_view path;     ///< path inside the sketch folder ("quadlab_rig.ino", "src/…/x.h")
  std::string_view content;  ///< the file's bytes
};

/// Every template, in a fixed order.
const std::vector<TemplateFile>& template_files();

}  // namespace quadlab::firmware
