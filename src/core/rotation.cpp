#include <cbostm/core/rotation.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cbostm {
namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
}  // namespace

Eigen::Matrix3d rotation_from_rpy_deg(const Eigen::Vector3d& rpy_deg) {
  const Eigen::Vector3d r = rpy_deg * kDegToRad;
  return (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d pose_from_xyz_rpy_deg(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy_deg(rpy_deg);
  T.translation() = xyz;
  return T;
}

Eigen::Vector3d rpy_deg_from_rotation(const Eigen::Matrix3d& R) {
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -sin p.
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  double roll = 0.0;
  double yaw = 0.0;
  if (std::abs(R(2, 0)) < 1.0 - 1e-9) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {  // gimbal lock: only yaw - roll (or yaw + roll) is defined; put it all in yaw
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return Eigen::Vector3d(roll, pitch, yaw) * kRadToDeg;
}

double rotation_angle_deg(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const double c = ((R_a.transpose() * R_b).trace() - 1.0) / 2.0;
  return std::acos(std::clamp(c, -1.0, 1.0)) * kRadToDeg;
}

}  // namespace cbostm
