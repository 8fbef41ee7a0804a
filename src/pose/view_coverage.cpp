#include "view_coverage.hpp"

#include <algorithm>
#include <cmath>

namespace cbostm::pose_detail {
namespace {
// Surfaces seen at grazing angles return little (the sensor drops them), so they are left out.
constexpr double kMinCosine = 0.5;
}  // namespace

ObservedCells::ObservedCells(const std::vector<Eigen::Vector3d>& world_points, double cell, double reach) {
  if (world_points.empty()) return;
  Eigen::AlignedBox3d box;
  for (const auto& p : world_points) box.extend(p);
  const double pad = reach + cell;
  origin_ = box.min() - Eigen::Vector3d::Constant(pad);
  inv_cell_ = 1.0 / cell;
  const Eigen::Vector3d extent = (box.max() - origin_ + Eigen::Vector3d::Constant(pad)) * inv_cell_;
  nx_ = static_cast<long>(std::ceil(extent.x()));
  ny_ = static_cast<long>(std::ceil(extent.y()));
  nz_ = static_cast<long>(std::ceil(extent.z()));
  mark_.assign(static_cast<std::size_t>(nx_ * ny_ * nz_), 0);
  const long r = static_cast<long>(std::ceil(reach * inv_cell_));
  const double reach2 = (reach + 0.5 * std::sqrt(3.0) * cell) * (reach + 0.5 * std::sqrt(3.0) * cell);
  for (const auto& p : world_points) {
    const Eigen::Vector3d g = (p - origin_) * inv_cell_;
    const long cx = static_cast<long>(g.x()), cy = static_cast<long>(g.y()), cz = static_cast<long>(g.z());
    for (long z = std::max(0L, cz - r); z <= std::min(nz_ - 1, cz + r); ++z)
      for (long y = std::max(0L, cy - r); y <= std::min(ny_ - 1, cy + r); ++y)
        for (long x = std::max(0L, cx - r); x <= std::min(nx_ - 1, cx + r); ++x) {
          const Eigen::Vector3d centre = origin_ + (Eigen::Vector3d(x, y, z) + Eigen::Vector3d::Constant(0.5)) * cell;
          if ((centre - p).squaredNorm() <= reach2) mark_[static_cast<std::size_t>(x + nx_ * (y + ny_ * z))] = 1;
        }
  }
}

double unseen_share(const PreparedReference& ref, const Eigen::Isometry3d& W_T_O, const Eigen::Vector3d& viewpoint,
                    const ObservedCells& observed, const std::optional<AreaBox>& crop, double margin,
                    std::size_t stride) {
  std::optional<Eigen::Isometry3d> A_T_O;
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  if (crop) {
    A_T_O = crop->W_T_A().inverse() * W_T_O;
    half = crop->size / 2.0 - Eigen::Vector3d::Constant(margin);
  }
  std::size_t facing = 0, unseen = 0;
  for (std::size_t i = 0; i < ref.points.size(); i += std::max<std::size_t>(1, stride)) {
    const Eigen::Vector3d p = W_T_O * ref.points[i];
    const Eigen::Vector3d to_sensor = viewpoint - p;
    if ((W_T_O.linear() * ref.normals[i]).dot(to_sensor) <= kMinCosine * to_sensor.norm()) continue;
    if (A_T_O && ((*A_T_O * ref.points[i]).cwiseAbs().array() > half.array()).any()) continue;
    ++facing;
    if (!observed.near(p)) ++unseen;
  }
  return facing == 0 ? 0.0 : static_cast<double>(unseen) / static_cast<double>(facing);
}

}  // namespace cbostm::pose_detail
