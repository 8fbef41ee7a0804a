// depth_to_frame: the pinhole back-projection. Computed in double and rounded once to float, so
// that a frame made here equals, to float rounding, what PCL's grabbers write for the same image.
#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_image.hpp>

#include "io/message_text.hpp"

#include <fmt/core.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace cbostm {
namespace {

bool positive_finite(double v) { return std::isfinite(v) && v > 0; }

void check(const DepthImageView& image, const PinholeIntrinsics& K, double depth_scale, const std::string& name) {
  if (!positive_finite(K.fx) || !positive_finite(K.fy) || !std::isfinite(K.cx) || !std::isfinite(K.cy)) {
    throw Error(fmt::format("{}: invalid intrinsics: fx {} fy {} cx {} cy {} (fx, fy must be > 0, all finite)", name,
                            K.fx, K.fy, K.cx, K.cy));
  }
  if (!positive_finite(depth_scale)) {
    throw Error(fmt::format("{}: depth scale {} must be a positive number (metres per unit)", name, depth_scale));
  }
  if (image.width != K.width || image.height != K.height) {
    throw Error(fmt::format("{}: image is {}x{} but the intrinsics are for {}x{}", name, image.width, image.height,
                            K.width, K.height));
  }
  if (image.width == 0 || image.height == 0 || image.data == nullptr) {
    throw Error(fmt::format("{}: empty depth image", name));
  }
  const std::size_t bytes_per_pixel = image.pixel == DepthPixel::u16 ? 2 : 4;
  if (image.row_step < std::size_t{image.width} * bytes_per_pixel) {
    throw Error(fmt::format("{}: row step {} is less than {} pixels of {} bytes", name, image.row_step, image.width,
                            bytes_per_pixel));
  }
}

// The stored value of pixel u of `row`, honouring the byte order.
double value_at(const DepthImageView& image, const std::uint8_t* row, std::uint32_t u) {
  const bool swap = image.big_endian != (std::endian::native == std::endian::big);
  if (image.pixel == DepthPixel::u16) {
    const std::uint8_t* p = row + 2 * std::size_t{u};
    std::uint16_t v = 0;
    std::memcpy(&v, p, 2);
    if (swap) v = static_cast<std::uint16_t>((v >> 8) | (v << 8));
    return v;
  }
  const std::uint8_t* p = row + 4 * std::size_t{u};
  std::uint32_t bits = 0;
  std::memcpy(&bits, p, 4);
  if (swap) bits = __builtin_bswap32(bits);
  float f = 0;
  std::memcpy(&f, &bits, 4);
  return f;
}

}  // namespace

Frame depth_to_frame(const DepthImageView& image, const PinholeIntrinsics& K, double depth_scale, std::string source) {
  const std::string name = io::display_name(source);
  check(image, K, depth_scale, name);
  Frame frame;
  frame.width = image.width;
  frame.height = image.height;
  frame.source = std::move(source);
  frame.intrinsics = K;
  frame.points.resize(std::size_t{image.width} * image.height);
  const Eigen::Vector3f nan = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  for (std::uint32_t v = 0; v < image.height; ++v) {
    const std::uint8_t* row = image.data + std::size_t{v} * image.row_step;
    const double y_per_z = (v - K.cy) / K.fy;
    Eigen::Vector3f* out = frame.points.data() + std::size_t{v} * image.width;
    for (std::uint32_t u = 0; u < image.width; ++u) {
      const double d = value_at(image, row, u);
      const double z = d * depth_scale;
      if (!(d > 0) || !std::isfinite(z)) {  // 0 = no return; negative or NaN cannot be a depth
        out[u] = nan;
        continue;
      }
      out[u] = Eigen::Vector3f(static_cast<float>((u - K.cx) * z / K.fx), static_cast<float>(y_per_z * z),
                               static_cast<float>(z));
    }
  }
  return frame;
}

}  // namespace cbostm
