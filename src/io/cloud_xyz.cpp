#include "io/cloud_xyz.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace cbostm::io {
namespace {

inline float load(const CoordColumn& c, std::size_t i) {
  const std::uint8_t* p = c.first + i * c.stride;
  if (c.is_double) {
    double d;
    std::memcpy(&d, p, sizeof d);
    // A double beyond float's range is infinite (then NaN), never an out-of-range conversion.
    if (!(std::fabs(d) <= std::numeric_limits<float>::max())) return std::numeric_limits<float>::infinity();
    return static_cast<float>(d);
  }
  float f;
  std::memcpy(&f, p, sizeof f);
  return f;
}

}  // namespace

void fill_xyz(const std::array<CoordColumn, 3>& c, std::size_t n, std::vector<Eigen::Vector3f>& out) {
  out.resize(n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    const float x = load(c[0], i), y = load(c[1], i), z = load(c[2], i);
    if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) {
      out[i] = Eigen::Vector3f(x, y, z);
    } else {
      out[i] = Eigen::Vector3f(nan, nan, nan);
    }
  }
}

}  // namespace cbostm::io
