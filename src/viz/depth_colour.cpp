#include <cbostm/viz/depth_colour.hpp>

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace cbostm::viz {

void DepthColourScale::validate() const {
  if (!std::isfinite(near_m) || !std::isfinite(far_m) || near_m < 0.0 || !(far_m > near_m))
    throw Error(fmt::format("depth colour scale: near {} m and far {} m must be finite with 0 <= near < far", near_m, far_m));
}

Rgb turbo(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = 0.13572138 + t * (4.61539260 + t * (-42.66032258 + t * (132.13108234 + t * (-152.94239396 + t * 59.28637943))));
  const double g = 0.09140261 + t * (2.19418839 + t * (4.84296658 + t * (-14.18503333 + t * (4.27729857 + t * 2.82956604))));
  const double b = 0.10667330 + t * (12.64194608 + t * (-60.58204836 + t * (110.36276771 + t * (-89.90310912 + t * 27.34824973))));
  auto byte = [](double x) { return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0, 1.0) * 255.0)); };
  return {byte(r), byte(g), byte(b)};
}

Rgb depth_colour(float z, const DepthColourScale& scale) {
  if (!std::isfinite(z)) return kNoReturnColour;
  return turbo((static_cast<double>(z) - scale.near_m) / (scale.far_m - scale.near_m));
}

}  // namespace cbostm::viz
