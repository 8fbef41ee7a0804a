#pragma once
// Poses as the site file and the CLI write them: xyz in metres, roll/pitch/yaw in degrees,
// R = Rz(yaw) * Ry(pitch) * Rx(roll).
#include <Eigen/Geometry>

namespace cbostm {

[[nodiscard]] Eigen::Matrix3d rotation_from_rpy_deg(const Eigen::Vector3d& rpy_deg);
[[nodiscard]] Eigen::Isometry3d pose_from_xyz_rpy_deg(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy_deg);
// Inverse of rotation_from_rpy_deg; pitch in [-90, 90], roll and yaw in (-180, 180].
[[nodiscard]] Eigen::Vector3d rpy_deg_from_rotation(const Eigen::Matrix3d& R);
// Angle of R_a^-1 * R_b in degrees, in [0, 180].
[[nodiscard]] double rotation_angle_deg(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

}  // namespace cbostm
