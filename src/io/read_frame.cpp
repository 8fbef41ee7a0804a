// read_frame: checks that the path is a readable file, then hands it to the reader for its
// extension. Every failure leaves as cbostm::Error naming the file.
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>

#include "io/readers.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <new>
#include <string>
#include <system_error>

namespace cbostm {

Frame read_frame(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) throw Error(fmt::format("{}: no such file", name));
  if (ec) throw Error(fmt::format("{}: cannot read: {}", name, ec.message()));
  if (std::filesystem::is_directory(status)) {
    throw Error(fmt::format("{}: is a directory, not a .pcd or .ply file", name));
  }
  if (!std::filesystem::is_regular_file(status)) throw Error(fmt::format("{}: not a regular file", name));
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(fmt::format("{}: cannot read: {}", name, ec.message()));

  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".pcd" && ext != ".ply") {
    throw Error(fmt::format("{}: unknown extension '{}' (expected .pcd or .ply)", name, path.extension().string()));
  }
  if (size == 0) throw Error(fmt::format("{}: empty file (0 bytes)", name));
  try {
    return ext == ".pcd" ? io::read_pcd(path, size) : io::read_ply(path, size);
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw Error(fmt::format("{}: out of memory while reading", name));
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: {}", name, e.what()));
  }
}

}  // namespace cbostm
