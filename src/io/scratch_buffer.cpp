#include "io/scratch_buffer.hpp"

#include <array>

namespace cbostm::io {

ScratchBuffer::ScratchBuffer(int slot, std::size_t bytes) {
  if (bytes > kScratchMax) {
    own_ = std::make_unique_for_overwrite<std::uint8_t[]>(bytes);
    data_ = own_.get();
    return;
  }
  thread_local std::array<std::vector<std::uint8_t>, 2> buffers;
  auto& b = buffers.at(static_cast<std::size_t>(slot));
  if (b.size() < bytes) b.resize(bytes);
  data_ = b.data();
}

}  // namespace cbostm::io
