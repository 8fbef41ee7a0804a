#pragma once
// The floor under an object leaks into the bottom of its crop (depth noise at 3 m is ~1.3 cm, in
// steps of ~2.7 cm), and a model laid flat can "explain" those points better than the upright truth.
// With the pose the robot believes, the floor comes in tilted too: a 1 deg mount or pitch error
// tilts it by 3-5 cm across a 2 m area, so it is no longer one height band. This finds that
// support surface as a plane (and drops it, if asked): seeded by the densest 1 cm height band
// among the lowest 10 cm of the crop (world z up), then fitted to the points within 2 cm of it,
// kept only when it tilts less than 6 deg, holds 5 % of the points and spreads wider than the object.
#include <Eigen/Core>

#include <optional>
#include <vector>

namespace cbostm::pose_detail {

// z = slope.x * x + slope.y * y + offset, world frame.
struct SupportPlane {
  Eigen::Vector2d slope = Eigen::Vector2d::Zero();
  double offset = 0.0;
  double share = 0.0;  // of the crop's points within 2 cm of it
  [[nodiscard]] double height_above(const Eigen::Vector3d& p) const {
    return p.z() - (slope.dot(p.head<2>()) + offset);
  }
};

// The support plane when there is one.
[[nodiscard]] std::optional<SupportPlane> find_support_plane(const std::vector<Eigen::Vector3d>& points,
                                                             double object_diameter);

// Removes the points up to 3 cm above the plane; returns how many.
std::size_t drop_support(std::vector<Eigen::Vector3d>& points, const SupportPlane& plane);

}  // namespace cbostm::pose_detail
