#pragma once
// Starting orientations W_R_O for the coarse search.
#include <Eigen/Geometry>

#include <vector>

namespace cbostm::pose_detail {

// n rotations spread evenly over SO(3): the super-Fibonacci spiral (Alexa, CVPR 2022), deterministic.
[[nodiscard]] std::vector<Eigen::Matrix3d> spread_rotations(int n);

// R_ref turned about the world z axis by 0, step, 2 step, ... below 360 deg.
[[nodiscard]] std::vector<Eigen::Matrix3d> yaw_turns(const Eigen::Matrix3d& R_ref, double step_deg);

}  // namespace cbostm::pose_detail
