#include "util/atomic_file.hpp"

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>
#include <unistd.h>

namespace cbostm {

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  std::error_code ec;
  // Checked first: rename(2) onto a directory fails only after the whole file was written.
  if (std::filesystem::is_directory(path, ec))
    throw Error(fmt::format("{}: is a directory; give a file name", path.string()));
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) throw Error(fmt::format("{}: cannot create directory: {}", path.string(), ec.message()));
  const std::filesystem::path tmp = path.string() + fmt::format(".tmp.{}", ::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw Error(fmt::format("{}: cannot write: {}", path.string(), std::strerror(errno)));
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size() &&
                       std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const int saved_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    std::filesystem::remove(tmp, ec);
    throw Error(fmt::format("{}: cannot write: {}", path.string(), std::strerror(saved_errno)));
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();  // before remove() reuses ec
    std::filesystem::remove(tmp, ec);
    throw Error(fmt::format("{}: cannot move the finished file into place: {}", path.string(), why));
  }
}

}  // namespace cbostm
