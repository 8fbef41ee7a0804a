// libFuzzer entry point for one reader, picked at build time by CBOSTM_FUZZ_FORMAT (pcd, ply).
#include "fuzz_input.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cbostm::fuzz::read_one(std::string_view(reinterpret_cast<const char*>(data), size), CBOSTM_FUZZ_FORMAT);
  return 0;
}
