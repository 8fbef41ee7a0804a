#include "support_plane.hpp"

#include <algorithm>
#include <cmath>

namespace cbostm::pose_detail {

std::optional<double> find_support_plane(std::vector<Eigen::Vector3d>& points, double object_diameter, bool drop,
                                         std::size_t& dropped) {
  dropped = 0;
  if (points.size() < 20) return std::nullopt;
  double z0 = points.front().z();
  for (const auto& p : points) z0 = std::min(z0, p.z());
  constexpr double kBin = 0.01, kLowest = 0.10, kAbove = 0.025;
  std::vector<std::size_t> bins(static_cast<std::size_t>(kLowest / kBin), 0);
  for (const auto& p : points) {
    const auto b = static_cast<std::size_t>((p.z() - z0) / kBin);
    if (b < bins.size()) ++bins[b];
  }
  const auto peak = static_cast<std::size_t>(std::max_element(bins.begin(), bins.end()) - bins.begin());
  const double lo = z0 + peak * kBin - kBin, hi = z0 + (peak + 1) * kBin + kBin;
  Eigen::Vector2d mn = Eigen::Vector2d::Constant(1e300), mx = -mn;
  std::size_t in_band = 0;
  for (const auto& p : points)
    if (p.z() >= lo && p.z() <= hi) {
      mn = mn.cwiseMin(p.head<2>());
      mx = mx.cwiseMax(p.head<2>());
      ++in_band;
    }
  if (in_band * 20 < points.size() || (mx - mn).norm() <= object_diameter) return std::nullopt;
  if (drop) {
    const double cut = z0 + (peak + 1) * kBin + kAbove;
    const auto end = std::remove_if(points.begin(), points.end(), [&](const Eigen::Vector3d& p) { return p.z() < cut; });
    dropped = static_cast<std::size_t>(points.end() - end);
    points.erase(end, points.end());
  }
  return z0 + (peak + 0.5) * kBin;
}

}  // namespace cbostm::pose_detail
