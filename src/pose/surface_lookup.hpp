#pragma once
// Nearest reference point of any point near the reference, in O(1): a dense grid around the
// reference whose cells hold the index of the reference point nearest to the cell centre. The
// nearest point is thus exact to about one cell; the point-to-plane residual uses that point's
// plane, so the error of the pose stays well below the cell size on flat parts.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace cbostm::pose_detail {

class SurfaceLookup {
 public:
  // cell [m] the grid spacing; margin [m] how far around the reference's bounding box it reaches.
  SurfaceLookup(const std::vector<Eigen::Vector3d>& points, double cell, double margin);

  // Index of the reference point nearest to x (in O), or -1 outside the grid.
  [[nodiscard]] int nearest(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d g = (x - origin_) * inv_cell_;
    if (!(g.x() >= 0.0 && g.y() >= 0.0 && g.z() >= 0.0)) return -1;
    const auto ix = static_cast<long>(g.x()), iy = static_cast<long>(g.y()), iz = static_cast<long>(g.z());
    if (ix >= nx_ || iy >= ny_ || iz >= nz_) return -1;
    return index_[static_cast<std::size_t>(ix + nx_ * (iy + ny_ * iz))];
  }
  [[nodiscard]] std::size_t cells() const { return index_.size(); }

 private:
  Eigen::Vector3d origin_;
  double inv_cell_ = 1.0;
  long nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<std::int32_t> index_;
};

}  // namespace cbostm::pose_detail
