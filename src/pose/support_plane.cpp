#include "support_plane.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cbostm::pose_detail {

namespace {
constexpr double kBin = 0.01, kLowest = 0.10, kAbove = 0.025, kBand = 0.02;
}  // namespace

std::optional<SupportPlane> find_support_plane(const std::vector<Eigen::Vector3d>& points, double object_diameter) {
  if (points.size() < 20) return std::nullopt;
  double z0 = points.front().z();
  for (const auto& p : points) z0 = std::min(z0, p.z());
  const double kMaxSlope = std::tan(6.0 * std::numbers::pi / 180.0);
  std::vector<std::size_t> bins(static_cast<std::size_t>(kLowest / kBin), 0);
  for (const auto& p : points) {
    const auto b = static_cast<std::size_t>((p.z() - z0) / kBin);
    if (b < bins.size()) ++bins[b];
  }
  const auto peak = static_cast<std::size_t>(std::max_element(bins.begin(), bins.end()) - bins.begin());
  SupportPlane plane;
  plane.offset = z0 + (static_cast<double>(peak) + 0.5) * kBin;
  // A few least-squares fits of z = a x + b y + c to the points near the current plane.
  std::size_t in_band = 0;
  Eigen::Vector2d mn, mx;
  for (int round = 0; round < 4; ++round) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    in_band = 0;
    mn = Eigen::Vector2d::Constant(1e300);
    mx = -mn;
    for (const auto& p : points) {
      if (std::abs(plane.height_above(p)) > kBand) continue;
      const Eigen::Vector3d row(p.x(), p.y(), 1.0);
      A += row * row.transpose();
      b += row * p.z();
      mn = mn.cwiseMin(p.head<2>());
      mx = mx.cwiseMax(p.head<2>());
      ++in_band;
    }
    if (in_band < 20) return std::nullopt;
    const Eigen::Vector3d x = A.ldlt().solve(b);
    if (!x.allFinite() || x.head<2>().norm() > kMaxSlope) break;  // keep the last plausible plane
    plane.slope = x.head<2>();
    plane.offset = x.z();
  }
  if (in_band * 20 < points.size() || (mx - mn).norm() <= object_diameter) return std::nullopt;
  plane.share = static_cast<double>(in_band) / static_cast<double>(points.size());
  return plane;
}

std::size_t drop_support(std::vector<Eigen::Vector3d>& points, const SupportPlane& plane) {
  const double cut = kBin / 2 + kAbove;
  const auto end = std::remove_if(points.begin(), points.end(),
                                  [&](const Eigen::Vector3d& p) { return plane.height_above(p) < cut; });
  const auto dropped = static_cast<std::size_t>(points.end() - end);
  points.erase(end, points.end());
  return dropped;
}

}  // namespace cbostm::pose_detail
