// What a dataset's stored depth value means, and turning it into linear depth.
#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_camera.hpp>

#include "io/message_text.hpp"

#include <fmt/core.h>

#include <bit>
#include <cstring>

namespace cbostm {
namespace {

// Pixel (row, col); `flipped` reads it in the byte order opposite to the one the image declares.
std::uint16_t u16_at(const DepthImage& image, std::size_t row, std::size_t col, bool flipped) {
  std::uint16_t v = 0;
  std::memcpy(&v, image.data.data() + row * image.row_step + 2 * col, 2);
  const bool big = image.big_endian != flipped;
  if (big != (std::endian::native == std::endian::big)) v = static_cast<std::uint16_t>((v >> 8) | (v << 8));
  return v;
}

// A same-sized image of host-order pixels of `pixel`, each f(stored value).
template <typename T, typename F>
DepthImage mapped(const DepthImage& in, DepthPixel pixel, bool flipped, F f) {
  DepthImage out;
  out.width = in.width;
  out.height = in.height;
  out.pixel = pixel;
  out.row_step = std::size_t{in.width} * sizeof(T);
  out.big_endian = std::endian::native == std::endian::big;
  out.data.resize(out.row_step * in.height);
  for (std::size_t r = 0; r < in.height; ++r) {
    for (std::size_t c = 0; c < in.width; ++c) {
      const T v = f(u16_at(in, r, c, flipped));
      std::memcpy(out.data.data() + r * out.row_step + c * sizeof(T), &v, sizeof(T));
    }
  }
  return out;
}

}  // namespace

DepthConvention parse_depth_convention(std::string_view name) {
  if (name == "linear") return DepthConvention::linear;
  if (name == "tum") return DepthConvention::tum;
  if (name == "sun") return DepthConvention::sun;
  if (name == "nyu") return DepthConvention::nyu;
  throw Error(fmt::format("unknown depth convention {} (expected linear, tum, sun or nyu)", io::quote_value(name)));
}

DepthImage apply_depth_convention(DepthImage image, DepthConvention convention) {
  if (convention == DepthConvention::linear || convention == DepthConvention::tum) return image;
  if (image.pixel != DepthPixel::u16) {
    throw Error(fmt::format("the {} depth convention is for 16-bit images, not float",
                            convention == DepthConvention::sun ? "sun" : "nyu"));
  }
  if (convention == DepthConvention::sun) {
    // SUN RGB-D's toolbox: depth = bitor(bitshift(v, -3), bitshift(v, 16 - 3)), in millimetres.
    return mapped<std::uint16_t>(image, DepthPixel::u16, false,
                                 [](std::uint16_t v) { return static_cast<std::uint16_t>((v >> 3) | (v << 13)); });
  }
  // NYU Depth v2's raw PGMs hold Kinect disparity little-endian, against the Netpbm spec (the NYU
  // toolbox swaps the bytes after imread); then metres = 351.3 / (1092.5 - v) (depth_rel2depth_abs).
  // 2047, the Kinect's no return, and anything past the pole give 0: no return.
  return mapped<float>(image, DepthPixel::f32, true, [](std::uint16_t v) {
    const double metres = 351.3 / (1092.5 - v);
    return v == 0 || metres <= 0 ? 0.0f : static_cast<float>(metres);
  });
}

}  // namespace cbostm
