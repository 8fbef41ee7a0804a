#pragma once
// The bytes a reader decodes: a file on disk or a buffer already in memory. Readers ask only for
// the ranges they need (the header first, then the data section whose size the header gave and
// the limits allowed), so a file is never read further than its header says it must be.
#include "io/scratch_buffer.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>

namespace cbostm::io {

class InputBytes {
 public:
  // `name` (already escaped for messages) is what failures are reported under.
  InputBytes(const std::filesystem::path& path, std::uint64_t size, std::string name);
  InputBytes(std::string_view memory, std::string name);

  [[nodiscard]] std::uint64_t size() const { return size_; }
  [[nodiscard]] const std::string& name() const { return name_; }

  // Up to n bytes at offset (fewer at the end of the input). The view stays valid until the next
  // call to view(); a file's bytes are read into a reused per-thread buffer.
  [[nodiscard]] std::string_view view(std::uint64_t offset, std::size_t n);

 private:
  std::string name_;
  std::uint64_t size_ = 0;
  std::string_view memory_;
  std::optional<std::ifstream> file_;
  std::optional<ScratchBuffer> buffer_;
};

}  // namespace cbostm::io
