#pragma once
// The two placements every scene builder uses: a translation, and a turn about z in degrees.
#include <Eigen/Geometry>

#include <numbers>

namespace cbostm::synth {

inline Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

inline Eigen::Isometry3d rz_deg(double deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

}  // namespace cbostm::synth
