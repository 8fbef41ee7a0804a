#pragma once
// The checks every reader of a path makes before it opens it: the file exists, is a regular file
// and not empty. `expected` says what was wanted ("a .pcd or .ply file") for a directory.
#include <cstdint>
#include <filesystem>
#include <string>

namespace cbostm::io {

// The file's size; throws cbostm::Error starting with `name` otherwise.
[[nodiscard]] std::uintmax_t readable_file_size(const std::filesystem::path& path, const std::string& name,
                                                const std::string& expected);

// Throws cbostm::Error "NAME: empty file (0 bytes)" for size 0.
void require_not_empty(std::uintmax_t size, const std::string& name);

}  // namespace cbostm::io
