#pragma once
// Where an object is and how it is turned, as the pose estimator found it (docs/pose.md).
#include <Eigen/Geometry>

#include <optional>
#include <vector>

namespace cbostm {

struct PoseEstimate {
  Eigen::Isometry3d W_T_O = Eigen::Isometry3d::Identity();
  double fitness = 0.0;                // share of points explained by the reference, in [0, 1]
  double rmse = 0.0;                   // [m] of the inliers
  std::optional<double> angle_deg;     // opening angle about the hinge, for hinged objects
  // The reference's rigid symmetries in O (W_T_O * S fits as well as W_T_O), for scoring against a truth.
  std::vector<Eigen::Isometry3d> symmetries;
};

}  // namespace cbostm
