#pragma once
// An object's area of interest: an oriented box in the world frame, and the voxel grid that
// spans it along its own axes.
#include <Eigen/Geometry>
#include <cstddef>

namespace cbostm {

struct AreaBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();   // [m], world frame
  Eigen::Vector3d size = Eigen::Vector3d::Ones();     // [m], edge lengths along the box's x, y, z
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();  // [deg], box axes in the world

  // Box frame A: origin at the centre, axes along the edges. p_W = W_T_A * p_A.
  [[nodiscard]] Eigen::Isometry3d W_T_A() const;
};

struct GridShape {
  int nx = 7;
  int ny = 5;
  int nz = 10;
  [[nodiscard]] std::size_t cells() const { return static_cast<std::size_t>(nx) * ny * nz; }
  // Bit of cell (x, y, z) in a signature.
  [[nodiscard]] std::size_t index(int x, int y, int z) const {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * (static_cast<std::size_t>(y) + static_cast<std::size_t>(ny) * z);
  }
  friend bool operator==(const GridShape&, const GridShape&) = default;
};

// The area grown by half a cell of `grid` on every side (same centre and axes): the box the
// half-cell counts of the shift search read (count_half_cell_occupancy, cbostm/core/occupancy.hpp).
[[nodiscard]] AreaBox grown_by_half_a_cell(const AreaBox& area, const GridShape& grid);

}  // namespace cbostm
