#pragma once
// The per-format readers behind cbostm::read_frame and read_frame_from_bytes. Both take a
// non-empty input and throw cbostm::Error whose message starts with in.name(); `source` becomes
// Frame::source.
#include <cbostm/core/frame.hpp>
#include <cbostm/io/frame_io.hpp>

#include "io/input_bytes.hpp"

#include <string>

namespace cbostm::io {

[[nodiscard]] Frame read_pcd(InputBytes& in, const std::string& source, const ReadLimits& limits);
[[nodiscard]] Frame read_ply(InputBytes& in, const std::string& source, const ReadLimits& limits);

}  // namespace cbostm::io
