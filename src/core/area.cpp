#include <cbostm/core/area.hpp>
#include <cbostm/core/rotation.hpp>

namespace cbostm {

Eigen::Isometry3d AreaBox::W_T_A() const { return pose_from_xyz_rpy_deg(center, rpy_deg); }

}  // namespace cbostm
