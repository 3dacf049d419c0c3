/// \file
/// Writing results: always to a temporary file in the destination directory, then renamed into
/// place, so that a failed or interrupted run never leaves a half-written file behind.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace quadlab::io {

/// Writes `content` to `path` atomically (temporary name + rename). Creates missing parent
/// directories. Throws InputError naming the path if it cannot be written.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace quadlab::io
