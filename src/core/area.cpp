#include <cbostm/core/area.hpp>
#include <cbostm/core/rotation.hpp>

namespace cbostm {

Eigen::Isometry3d AreaBox::W_T_A() const { return pose_from_xyz_rpy_deg(center, rpy_deg); }

AreaBox grown_by_half_a_cell(const AreaBox& area, const GridShape& grid) {
  AreaBox grown = area;
  const Eigen::Vector3d cells(grid.nx, grid.ny, grid.nz);
  grown.size += area.size.cwiseQuotient(cells);
  return grown;
}

}  // namespace cbostm
