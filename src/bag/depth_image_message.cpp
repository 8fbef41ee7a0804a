#include <cbostm/bag/message_frames.hpp>

#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_image.hpp>

#include "io/checked_size.hpp"
#include "io/message_text.hpp"
#include "io/read_limits.hpp"

#include <fmt/core.h>

#include <cmath>

namespace cbostm::bag {

Frame image_to_frame(const ImageMessage& image, const CameraInfoMessage& info, const std::string& info_topic,
                     const std::string& name, const ReadLimits& limits) {
  DepthImageView view;
  double depth_scale = 1.0;
  std::uint32_t pixel_bytes = 0;
  if (image.encoding == "16UC1" || image.encoding == "mono16") {
    view.pixel = DepthPixel::u16;
    depth_scale = 0.001;  // REP 118: 16-bit depth is millimetres
    pixel_bytes = 2;
  } else if (image.encoding == "32FC1") {
    view.pixel = DepthPixel::f32;
    pixel_bytes = 4;
  } else {
    throw Error(fmt::format("{}: Image encoding {} is not a depth encoding (16UC1 or mono16 in mm, 32FC1 in m)", name,
                            io::quote_value(image.encoding)));
  }
  const auto pixels = io::checked_mul(image.width, image.height);
  if (!pixels || *pixels > limits.max_points)
    throw Error(fmt::format("{}: Image of {} x {} pixels, {}", name, image.width, image.height,
                            io::beyond_limit(io::Limit::points, limits.max_points)));
  if (std::uint64_t{image.step} < std::uint64_t{image.width} * pixel_bytes)
    throw Error(fmt::format("{}: Image step {} is less than width {} x {} bytes", name, image.step, image.width,
                            pixel_bytes));
  if (image.data.size() < std::uint64_t{image.step} * image.height)
    throw Error(fmt::format("{}: Image data has {} bytes; {} rows of step {} need {}", name, image.data.size(),
                            image.height, image.step, std::uint64_t{image.step} * image.height));
  if (info.width != image.width || info.height != image.height)
    throw Error(fmt::format("{}: the image is {} x {} but its CameraInfo on {} says {} x {}", name, image.width,
                            image.height, info_topic, info.width, info.height));
  const PinholeIntrinsics K{info.width, info.height, info.K[0], info.K[4], info.K[2], info.K[5]};
  if (!(std::isfinite(K.fx) && std::isfinite(K.fy) && K.fx > 0 && K.fy > 0 && std::isfinite(K.cx) && std::isfinite(K.cy)))
    throw Error(fmt::format("{}: its CameraInfo on {} has no usable focal lengths (K = [{}, {}, {}; {}, {}, {}; ...])",
                            name, info_topic, info.K[0], info.K[1], info.K[2], info.K[3], info.K[4], info.K[5]));
  view.data = image.data.data();
  view.width = image.width;
  view.height = image.height;
  view.row_step = image.step;
  view.big_endian = image.big_endian;
  Frame frame = depth_to_frame(view, K, depth_scale, name);
  frame.stamp = image.header.stamp();
  return frame;
}

}  // namespace cbostm::bag
