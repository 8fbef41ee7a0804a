#pragma once
// A depth camera's pinhole model: where a point in the sensor frame S (x right, y down, z forward,
// metres) lands in the image, u = fx x / z + cx, v = fy y / z + cy (pixel centres at integers).
#include <cstdint>

namespace cbostm {

struct PinholeIntrinsics {
  std::uint32_t width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

}  // namespace cbostm
