#include <cbostm/area.hpp>
#include <cbostm/pose.hpp>

namespace cbostm {

Eigen::Isometry3d AreaBox::W_T_A() const { return pose_from_xyz_rpy_deg(center, rpy_deg); }

}  // namespace cbostm
