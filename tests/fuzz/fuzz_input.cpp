#include "fuzz_input.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_camera.hpp>
#include <cbostm/io/depth_image.hpp>
#include <cbostm/io/frame_io.hpp>

#include <cstdio>
#include <cstdlib>

namespace cbostm::fuzz {

// Limits small enough that a fuzzer's short input claiming a huge cloud is refused quickly, as a
// real one is by the default limits; the checks exercised are the same.
ReadLimits fuzz_limits() {
  ReadLimits l;
  l.max_points = 1'000'000;
  l.max_data_bytes = 64u << 20;
  return l;
}

void check_frame(const Frame& f) {
  // What every caller relies on: the shape matches the points, normals are none or one each.
  const bool shaped = f.points.size() == std::size_t{f.width} * f.height || (f.points.empty() && f.width == 0);
  if (!shaped || (!f.normals.empty() && f.normals.size() != f.points.size())) {
    std::fprintf(stderr, "inconsistent frame: %zu points, %u x %u, %zu normals\n", f.points.size(), f.width, f.height,
                 f.normals.size());
    std::abort();
  }
  for (const auto& p : f.points) {
    if (p.array().isNaN().any() && !p.array().isNaN().all()) {
      std::fprintf(stderr, "a point is NaN in some coordinates only\n");
      std::abort();
    }
  }
}

namespace {

// A depth image through its reader, then back-projected with fixed intrinsics sized to the image
// (and, for 16-bit images, through the sun and nyu conventions too).
Frame depth_frame(std::string_view bytes, const std::string& format) {
  const DepthImage image = read_depth_image_from_bytes(bytes, "input." + format, fuzz_limits());
  const PinholeIntrinsics K{image.width, image.height, 525.0, 525.0, image.width / 2.0, image.height / 2.0};
  if (image.pixel == DepthPixel::u16) {
    (void)depth_to_frame(apply_depth_convention(image, DepthConvention::sun).view(), K, 0.001, "input");
    (void)depth_to_frame(apply_depth_convention(image, DepthConvention::nyu).view(), K, 1.0, "input");
  }
  return depth_to_frame(image.view(), K, 0.001, "input");
}

}  // namespace

void read_frame_input(std::string_view bytes, const std::string& format) {
  try {
    check_frame(is_depth_format(format) ? depth_frame(bytes, format)
                                        : read_frame_from_bytes(bytes, "input." + format, fuzz_limits()));
  } catch (const Error&) {
    // A clean refusal is a correct answer.
  }
}

}  // namespace cbostm::fuzz
