// libFuzzer entry point for one reader, picked at build time by CBOSTM_FUZZ_FORMAT (pcd, ply,
// site, template, predictions, bag, bag_messages).
#include "fuzz_input.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
#if CBOSTM_FUZZ_BAG_MESSAGES
  cbostm::fuzz::read_bag_message_input(bytes);
#elif CBOSTM_FUZZ_BAG
  cbostm::fuzz::read_bag_input(bytes);
#elif CBOSTM_FUZZ_FRAME
  cbostm::fuzz::read_frame_input(bytes, CBOSTM_FUZZ_FORMAT);
#else
  cbostm::fuzz::read_file_input(bytes, CBOSTM_FUZZ_FORMAT);
#endif
  return 0;
}
