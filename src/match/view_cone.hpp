#pragma once
// Whether an area lies in an organised frame's view. Private to matching.
#include <cbostm/core/frame_view.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace cbostm::detail {

// The angular extent of an organised frame, read off its valid points (every 7th, enough for the
// bounds), so that an area hidden behind an obstruction still counts as in view.
struct ViewCone {
  bool known = false;
  float tan_x = 0.0F, tan_y = 0.0F;
  static constexpr double kMaxRange = 10.0;  // [m] beyond every depth camera of this class

  explicit ViewCone(const FrameView& f) {
    if (!f.organised()) return;
    for (std::size_t i = 0; i < f.size(); i += 7) {
      const Eigen::Vector3f p = f.point(i);
      if (!(p.z() > 0.0F) || !p.allFinite()) continue;
      tan_x = std::max(tan_x, std::abs(p.x() / p.z()));
      tan_y = std::max(tan_y, std::abs(p.y() / p.z()));
      known = true;
    }
  }
  [[nodiscard]] bool sees(const Eigen::Vector3d& p_S) const {
    return known && p_S.z() > 0.0 && p_S.z() <= kMaxRange && std::abs(p_S.x()) <= tan_x * p_S.z() &&
           std::abs(p_S.y()) <= tan_y * p_S.z();
  }
};

}  // namespace cbostm::detail
