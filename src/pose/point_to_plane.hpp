#pragma once
// Robust point-to-plane ICP against a prepared reference: one Gauss-Newton step at a time, for a
// free pose (6 DoF) or for a leaf turning about a hinge (1 DoF), and the fit of a pose.
#include "surface_lookup.hpp"

#include <Eigen/Geometry>

#include <vector>

namespace cbostm::pose_detail {

struct PreparedReference {
  std::vector<Eigen::Vector3d> points;   // O
  std::vector<Eigen::Vector3d> normals;  // O, unit
  SurfaceLookup lookup;
  bool outward = false;  // normals point out of the solid
};

// Where the sensor was, world frame, when known and the reference's normals are outward.
using Viewpoint = const Eigen::Vector3d*;

struct Step {
  double translation = 0.0;  // [m] of the update
  double rotation = 0.0;     // [rad]
  std::size_t used = 0;      // correspondences within max_dist
};

// Observed world points p are moved into O by O_T_W; each is paired with its nearest reference
// point q (within max_dist) and weighted by Huber's function of r = n_q . (O_T_W p - q) with
// threshold `huber` [m]. Updates O_T_W on the left.
Step step_free(const PreparedReference& ref, const std::vector<Eigen::Vector3d>& world_points, Eigen::Isometry3d& O_T_W,
               double max_dist, double huber, Viewpoint viewpoint);

// The pose of a hinged leaf: W_T_O(theta) = Rot(axis through point, theta) * W_T_O0.
struct HingeModel {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit
  Eigen::Isometry3d W_T_O0 = Eigen::Isometry3d::Identity();
  [[nodiscard]] Eigen::Isometry3d W_T_O(double theta_rad) const;
};
Step step_hinge(const PreparedReference& ref, const std::vector<Eigen::Vector3d>& world_points, const HingeModel& hinge,
                double& theta_rad, double max_dist, double huber, Viewpoint viewpoint);

struct Fit {
  double score = 0.0;    // mean of min(d^2, inlier^2) / inlier^2 over all points, d = distance to the reference; lower is better
  double fitness = 0.0;  // share of points with d <= inlier
  double rmse = 0.0;     // [m] point-to-plane residual of those points
};
[[nodiscard]] Fit evaluate_fit(const PreparedReference& ref, const std::vector<Eigen::Vector3d>& world_points,
                               const Eigen::Isometry3d& O_T_W, double inlier, Viewpoint viewpoint);

}  // namespace cbostm::pose_detail
