#pragma once
// Writes a whole file or nothing: a temporary file beside the target, flushed, then renamed over it.
#include <filesystem>
#include <string_view>

namespace cbostm {

void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace cbostm
