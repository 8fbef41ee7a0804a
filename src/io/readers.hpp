#pragma once
// The per-format readers behind cbostm::read_frame. Both expect an existing, non-empty regular
// file and throw cbostm::Error whose message starts with the file name.
#include <cbostm/core/frame.hpp>

#include <cstdint>
#include <filesystem>

namespace cbostm::io {

[[nodiscard]] Frame read_pcd(const std::filesystem::path& path, std::uintmax_t file_size);
[[nodiscard]] Frame read_ply(const std::filesystem::path& path, std::uintmax_t file_size);

}  // namespace cbostm::io
