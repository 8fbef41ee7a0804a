// read_depth_frame: a depth image file, its convention and its camera, as an organised frame.
#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_camera.hpp>

#include "io/message_text.hpp"

#include <fmt/core.h>

namespace cbostm {
namespace {

// The scale when none is given: what the convention's datasets use; float images are in metres.
double default_scale(DepthConvention convention, DepthPixel stored) {
  if (convention == DepthConvention::tum) return 1.0 / 5000.0;
  if (convention == DepthConvention::nyu || stored == DepthPixel::f32) return 1.0;
  return 0.001;
}

Frame to_frame(DepthImage image, const DepthReading& reading, const std::string& source) {
  const std::string name = io::display_name(source);
  if (reading.convention == DepthConvention::nyu && reading.depth_scale) {
    throw Error(fmt::format("{}: the nyu convention stores disparity, so a depth scale does not apply", name));
  }
  const double scale = reading.depth_scale.value_or(default_scale(reading.convention, image.pixel));
  try {
    image = apply_depth_convention(std::move(image), reading.convention);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", name, e.what()));
  }
  return depth_to_frame(image.view(), reading.K, scale, source);
}

}  // namespace

Frame read_depth_frame(const std::filesystem::path& path, const DepthReading& reading) {
  return read_depth_frame(path, reading, ReadLimits::from_environment());
}

Frame read_depth_frame(const std::filesystem::path& path, const DepthReading& reading, const ReadLimits& limits) {
  return to_frame(read_depth_image(path, limits), reading, path.string());
}

Frame read_depth_frame_from_bytes(std::string_view bytes, const std::filesystem::path& name,
                                  const DepthReading& reading, const ReadLimits& limits) {
  return to_frame(read_depth_image_from_bytes(bytes, name, limits), reading, name.string());
}

}  // namespace cbostm
