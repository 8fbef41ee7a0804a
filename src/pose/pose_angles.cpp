#include <cbostm/core/rotation.hpp>
#include <cbostm/pose/pose_estimator.hpp>

#include <cmath>
#include <numbers>

namespace cbostm {

double hinge_angle_deg(const Eigen::Isometry3d& W_T_O, const Eigen::Isometry3d& W_T_O_closed, const Hinge& hinge) {
  // Swing-twist split of the relative turn (world frame): the twist about the axis is the opening.
  const Eigen::Quaterniond q(W_T_O.linear() * W_T_O_closed.linear().transpose());
  const Eigen::Vector3d a = hinge.axis.normalized();
  double deg = 2.0 * std::atan2(q.vec().dot(a), q.w()) * 180.0 / std::numbers::pi;
  while (deg > 180.0) deg -= 360.0;
  while (deg <= -180.0) deg += 360.0;
  return deg;
}

PoseError pose_error(const Eigen::Isometry3d& W_T_O_est, const Eigen::Isometry3d& W_T_O_true,
                     const std::vector<Eigen::Isometry3d>& symmetries) {
  PoseError best;
  best.position_m = (W_T_O_est.translation() - W_T_O_true.translation()).norm();
  best.rotation_deg = rotation_angle_deg(W_T_O_est.linear(), W_T_O_true.linear());
  for (const Eigen::Isometry3d& S : symmetries) {
    const Eigen::Isometry3d T = W_T_O_true * S;
    const double rot = rotation_angle_deg(W_T_O_est.linear(), T.linear());
    if (rot < best.rotation_deg) {
      best.rotation_deg = rot;
      best.position_m = (W_T_O_est.translation() - T.translation()).norm();
    }
  }
  return best;
}

}  // namespace cbostm
