#include "io/input_bytes.hpp"

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace cbostm::io {

InputBytes::InputBytes(const std::filesystem::path& path, std::uint64_t size, std::string name)
    : name_(std::move(name)), size_(size), file_(std::in_place, path, std::ios::binary) {
  if (!*file_) throw Error(fmt::format("{}: cannot open: {}", name_, std::strerror(errno)));
}

InputBytes::InputBytes(std::string_view memory, std::string name)
    : name_(std::move(name)), size_(memory.size()), memory_(memory) {}

std::string_view InputBytes::view(std::uint64_t offset, std::size_t n) {
  if (offset >= size_) return {};
  const auto len = static_cast<std::size_t>(std::min<std::uint64_t>(n, size_ - offset));
  if (!file_) return memory_.substr(static_cast<std::size_t>(offset), len);
  buffer_.reset();
  buffer_.emplace(0, len);
  file_->clear();
  file_->seekg(static_cast<std::streamoff>(offset));
  file_->read(reinterpret_cast<char*>(buffer_->data()), static_cast<std::streamsize>(len));
  // A file that shrank since it was measured reads short; the reader then reports truncation.
  const auto got = static_cast<std::size_t>(std::max<std::streamsize>(file_->gcount(), 0));
  return {reinterpret_cast<const char*>(buffer_->data()), got};
}

}  // namespace cbostm::io
