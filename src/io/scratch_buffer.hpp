#pragma once
// Per-thread byte buffers reused from one read to the next. On this kind of machine the first
// touch of freshly mapped memory costs more than decoding into it: a 640x480 binary_compressed
// frame took ~40 ms with a fresh 5 MB buffer per read and ~6 ms with a reused one. Requests above
// kScratchMax get a buffer of their own, so one huge cloud does not stay pinned in memory.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace cbostm::io {

constexpr std::size_t kScratchMax = 64u * 1024u * 1024u;

class ScratchBuffer {
 public:
  // slot picks one of a few independent buffers (a read may need two at once).
  ScratchBuffer(int slot, std::size_t bytes);
  [[nodiscard]] std::uint8_t* data() { return data_; }

 private:
  std::unique_ptr<std::uint8_t[]> own_;
  std::uint8_t* data_ = nullptr;
};

}  // namespace cbostm::io
