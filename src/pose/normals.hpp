#pragma once
// Surface normals of a reference cloud that came without them: the direction of least spread of
// the neighbours within `radius` (PCA). A point with fewer than 3 neighbours gets the direction
// from the cloud's centre, which is at least a stable choice.
#include <Eigen/Core>

#include <vector>

namespace cbostm::pose_detail {

[[nodiscard]] std::vector<Eigen::Vector3d> estimate_normals(const std::vector<Eigen::Vector3d>& points, double radius);

}  // namespace cbostm::pose_detail
