#include <cbostm/bag/message_frames.hpp>

#include <cbostm/core/error.hpp>

#include "io/depth_readers.hpp"
#include "io/message_text.hpp"

#include <fmt/core.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

namespace cbostm::bag {
namespace {

// compressed_depth_image_transport's ConfigHeader, as it is written on little-endian robots.
constexpr std::size_t kConfigHeaderBytes = 12;

float float_at(const std::vector<std::uint8_t>& data, std::size_t at) {
  float v = 0.0f;
  std::memcpy(&v, data.data() + at, sizeof v);
  return v;
}

}  // namespace

ImageMessage decode_compressed_depth(const CompressedImageMessage& m, const std::string& name, const ReadLimits& limits) {
  // "16UC1; compressedDepth" (older), "16UC1; compressedDepth png", "32FC1; compressedDepth png".
  const auto semicolon = m.format.find(';');
  const std::string encoding = m.format.substr(0, semicolon);
  const std::string codec = semicolon == std::string::npos ? std::string() : m.format.substr(semicolon + 1);
  const bool png = codec == " compressedDepth" || codec == " compressedDepth png";
  if (!png || (encoding != "16UC1" && encoding != "32FC1"))
    throw Error(fmt::format("{}: CompressedImage format {} is not read (expected \"16UC1; compressedDepth png\" or "
                            "\"32FC1; compressedDepth png\")",
                            name, io::quote_value(m.format)));
  if (m.data.size() <= kConfigHeaderBytes)
    throw Error(fmt::format("{}: compressedDepth data of {} bytes is shorter than its {}-byte header", name,
                            m.data.size(), kConfigHeaderBytes));
  const std::string_view png_bytes(reinterpret_cast<const char*>(m.data.data()) + kConfigHeaderBytes,
                                   m.data.size() - kConfigHeaderBytes);
  const DepthImage depth = io::read_png_depth(png_bytes, name + ": compressedDepth PNG", limits);

  ImageMessage out;
  out.header = m.header;
  out.width = depth.width;
  out.height = depth.height;
  if (encoding == "16UC1") {
    out.encoding = "16UC1";
    out.big_endian = depth.big_endian;
    out.step = static_cast<std::uint32_t>(depth.row_step);
    out.data = depth.data;
    return out;
  }
  const float a = float_at(m.data, 4), b = float_at(m.data, 8);
  out.encoding = "32FC1";
  out.step = depth.width * 4;
  out.data.resize(std::size_t{out.step} * depth.height);
  for (std::uint32_t r = 0; r < depth.height; ++r)
    for (std::uint32_t c = 0; c < depth.width; ++c) {
      const std::uint8_t* p = depth.data.data() + r * depth.row_step + 2 * c;
      const std::uint16_t v = depth.big_endian ? static_cast<std::uint16_t>(p[0] << 8 | p[1])
                                               : static_cast<std::uint16_t>(p[1] << 8 | p[0]);
      const float metres = v == 0 ? std::numeric_limits<float>::quiet_NaN() : a / (static_cast<float>(v) - b);
      std::memcpy(out.data.data() + std::size_t{r} * out.step + 4 * c, &metres, 4);
    }
  return out;
}

}  // namespace cbostm::bag
