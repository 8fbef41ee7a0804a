// PGM P5 ("raw" greymap), parsed here per the Netpbm spec: "P5", then width, height and maxval as
// decimal numbers separated by whitespace, where a '#' starts a comment that runs to the end of the
// line; exactly one whitespace byte; then the raster, one byte per sample when maxval < 256, else
// two, most significant first. Samples are depth values as stored (not normalised by maxval).
#include <cbostm/core/error.hpp>

#include "io/depth_readers.hpp"
#include "io/read_limits.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <bit>
#include <cstring>

namespace cbostm::io {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

class HeaderScanner {
 public:
  HeaderScanner(std::string_view bytes, const std::string& name, std::uint64_t max_header)
      : bytes_(bytes.substr(0, static_cast<std::size_t>(std::min<std::uint64_t>(bytes.size(), max_header)))),
        whole_(bytes.size()), name_(name), max_header_(max_header) {}

  // The next header number, after whitespace and comments.
  std::uint64_t number(const char* what) {
    skip_space_and_comments();
    const std::size_t start = pos_;
    std::uint64_t v = 0;
    while (pos_ < bytes_.size() && bytes_[pos_] >= '0' && bytes_[pos_] <= '9') {
      v = v * 10 + static_cast<std::uint64_t>(bytes_[pos_] - '0');
      if (v > 0xffffffffull) throw Error(fmt::format("{}: PGM header: {} is too large", name_, what));
      ++pos_;
    }
    if (pos_ == start) throw Error(fmt::format("{}: PGM header: {} {}", name_, what, missing()));
    return v;
  }

  // The single whitespace byte that ends the header; returns where the raster starts.
  std::size_t end_of_header() {
    if (pos_ >= bytes_.size()) throw Error(fmt::format("{}: PGM header: no raster after maxval {}", name_, missing()));
    if (!is_space(bytes_[pos_])) throw Error(fmt::format("{}: PGM header: maxval must be followed by whitespace", name_));
    return pos_ + 1;
  }

 private:
  void skip_space_and_comments() {
    while (pos_ < bytes_.size()) {
      if (is_space(bytes_[pos_])) {
        ++pos_;
      } else if (bytes_[pos_] == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && bytes_[pos_] != '\r') ++pos_;
      } else {
        return;
      }
    }
  }

  std::string missing() const {
    if (pos_ < bytes_.size()) return "is not a number";
    if (bytes_.size() < whole_) return fmt::format("not found: header {}", beyond_limit(Limit::header_bytes, max_header_));
    return "is missing (the file ends in the header)";
  }

  std::string_view bytes_;
  std::uint64_t whole_;
  const std::string& name_;
  std::uint64_t max_header_;
  std::size_t pos_ = 2;  // after "P5"
};

}  // namespace

DepthImage read_pgm_depth(std::string_view bytes, const std::string& name, const ReadLimits& limits) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2')) {
    throw Error(fmt::format("{}: not a PGM file (expected magic P5)", name));
  }
  if (bytes[1] == '2') throw Error(fmt::format("{}: plain (ascii, P2) PGM is not supported; use raw P5", name));
  HeaderScanner header(bytes, name, limits.max_header_bytes);
  const std::uint64_t width = header.number("width");
  const std::uint64_t height = header.number("height");
  const std::uint64_t maxval = header.number("maxval");
  if (maxval == 0 || maxval > 65535) {
    throw Error(fmt::format("{}: PGM header: maxval {} is out of range (1 to 65535)", name, maxval));
  }
  const std::size_t raster = header.end_of_header();
  const std::uint64_t in_bytes = maxval < 256 ? 1 : 2;
  const std::uint64_t need = checked_image_bytes(name, width, height, in_bytes, limits);
  const std::uint64_t have = bytes.size() - raster;
  if (have < need) {
    throw Error(fmt::format("{}: truncated: {} bytes of pixels, expected {} ({}x{}, {} byte(s) per sample)", name, have,
                            need, width, height, in_bytes));
  }
  DepthImage image;
  image.width = static_cast<std::uint32_t>(width);
  image.height = static_cast<std::uint32_t>(height);
  image.row_step = static_cast<std::size_t>(width) * 2;
  image.pixel = DepthPixel::u16;
  image.data.resize(static_cast<std::size_t>(width * height * 2));
  const auto* in = reinterpret_cast<const std::uint8_t*>(bytes.data() + raster);
  const std::size_t samples = static_cast<std::size_t>(width * height);
  std::uint64_t above = 0;
  if (in_bytes == 2) {
    image.big_endian = true;  // kept as stored
    std::memcpy(image.data.data(), in, samples * 2);
    for (std::size_t i = 0; i < samples; ++i) above += (std::uint64_t{in[2 * i]} << 8 | in[2 * i + 1]) > maxval;
  } else {
    image.big_endian = std::endian::native == std::endian::big;  // widened to host-order u16
    for (std::size_t i = 0; i < samples; ++i) {
      const std::uint16_t v = in[i];
      std::memcpy(image.data.data() + 2 * i, &v, 2);
      above += v > maxval;
    }
  }
  if (above > 0) throw Error(fmt::format("{}: {} samples are above the header's maxval {}", name, above, maxval));
  return image;
}

}  // namespace cbostm::io
