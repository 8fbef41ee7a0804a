#pragma once
// How much of what a pose says the camera should have seen was seen: of the reference's points that
// face the sensor and lie inside the crop, the share with an observed point nearby. The fit of the
// observed points to the reference cannot tell a box from a smaller one inside it (a 0.40x0.30x0.25 m
// box lying on another face explains the same points within a few cm); the smaller one leaves part
// of the observed faces unexplained only by a few points, but the wrong one shows the camera faces
// where it saw nothing.
#include "point_to_plane.hpp"

#include <cbostm/core/area.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <vector>

namespace cbostm::pose_detail {

// The observed points as a dense grid of cells that have one within `reach` of their centre.
class ObservedCells {
 public:
  ObservedCells(const std::vector<Eigen::Vector3d>& world_points, double cell, double reach);
  [[nodiscard]] bool near(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d g = (x - origin_) * inv_cell_;
    if (!(g.x() >= 0.0 && g.y() >= 0.0 && g.z() >= 0.0)) return false;
    const auto ix = static_cast<long>(g.x()), iy = static_cast<long>(g.y()), iz = static_cast<long>(g.z());
    if (ix >= nx_ || iy >= ny_ || iz >= nz_) return false;
    return mark_[static_cast<std::size_t>(ix + nx_ * (iy + ny_ * iz))] != 0;
  }

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double inv_cell_ = 1.0;
  long nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<std::uint8_t> mark_;
};

// Share in [0, 1] of the reference's sensor-facing points (outward normals) inside `crop` (shrunk by
// `margin` so the crop's own edge does not count) that have no observed point near them; 0 when none
// qualifies. `stride` takes every n-th reference point.
[[nodiscard]] double unseen_share(const PreparedReference& ref, const Eigen::Isometry3d& W_T_O,
                                  const Eigen::Vector3d& viewpoint, const ObservedCells& observed,
                                  const std::optional<AreaBox>& crop, double margin, std::size_t stride);

}  // namespace cbostm::pose_detail
