#include "io/input_file.hpp"

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <system_error>

namespace cbostm::io {

std::uintmax_t readable_file_size(const std::filesystem::path& path, const std::string& name,
                                  const std::string& expected) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) throw Error(fmt::format("{}: no such file", name));
  if (ec) throw Error(fmt::format("{}: cannot read: {}", name, ec.message()));
  if (std::filesystem::is_directory(status)) throw Error(fmt::format("{}: is a directory, not {}", name, expected));
  if (!std::filesystem::is_regular_file(status)) throw Error(fmt::format("{}: not a regular file", name));
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(fmt::format("{}: cannot read: {}", name, ec.message()));
  return size;
}

void require_not_empty(std::uintmax_t size, const std::string& name) {
  if (size == 0) throw Error(fmt::format("{}: empty file (0 bytes)", name));
}

}  // namespace cbostm::io
