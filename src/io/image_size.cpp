// The one size check every depth image reader makes before it allocates pixels.
#include <cbostm/core/error.hpp>

#include "io/checked_size.hpp"
#include "io/depth_readers.hpp"
#include "io/read_limits.hpp"

#include <fmt/core.h>

namespace cbostm::io {

std::uint64_t checked_image_bytes(const std::string& name, std::uint64_t width, std::uint64_t height,
                                  std::uint64_t bytes_per_pixel, const ReadLimits& limits) {
  if (width == 0 || height == 0) throw Error(fmt::format("{}: image size {}x{} is empty", name, width, height));
  const auto pixels = checked_mul(width, height);
  if (!pixels || *pixels > limits.max_points) {
    throw Error(fmt::format("{}: image size {}x{} is {}", name, width, height,
                            beyond_limit(Limit::points, limits.max_points)));
  }
  const auto bytes = checked_mul(*pixels, bytes_per_pixel);
  if (!bytes || *bytes > limits.max_data_bytes) {
    throw Error(fmt::format("{}: image size {}x{} is {}", name, width, height,
                            beyond_limit(Limit::data_bytes, limits.max_data_bytes)));
  }
  return *bytes;
}

}  // namespace cbostm::io
