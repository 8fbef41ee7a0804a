#pragma once
// One point per occupied voxel (the mean of its points), in the order the voxels are first met,
// so that the result does not depend on hashing.
#include <Eigen/Core>

#include <vector>

namespace cbostm::pose_detail {

// NaN/Inf points are skipped. voxel > 0 [m].
[[nodiscard]] std::vector<Eigen::Vector3d> voxel_thin(const std::vector<Eigen::Vector3f>& points, double voxel);

}  // namespace cbostm::pose_detail
