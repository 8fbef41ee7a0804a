#pragma once
// One fuzzer input through one reader: the same call for the libFuzzer targets and the corpus
// replay, so a crash found by one is reproduced by the other.
#include <string>
#include <string_view>

namespace cbostm::fuzz {

// Reads `bytes` as a file of `format` ("pcd" or "ply"). Returns normally for a frame or a
// cbostm::Error; any other exception is a finding and is thrown on.
void read_one(std::string_view bytes, const std::string& format);

}  // namespace cbostm::fuzz
