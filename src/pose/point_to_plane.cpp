#include "point_to_plane.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace cbostm::pose_detail {
namespace {

// A surface facing away from the sensor cannot have been seen.
bool faces(const PreparedReference& ref, int k, const Eigen::Vector3d* viewpoint_O) {
  if (viewpoint_O == nullptr) return true;
  const auto i = static_cast<std::size_t>(k);
  return ref.normals[i].dot(*viewpoint_O - ref.points[i]) > 0.0;
}

double huber_weight(double r, double k) {
  const double a = std::abs(r);
  return a <= k ? 1.0 : k / a;
}

}  // namespace

Step step_free(const PreparedReference& ref, const std::vector<Eigen::Vector3d>& world_points, Eigen::Isometry3d& O_T_W,
               double max_dist, double huber, Viewpoint viewpoint) {
  const Eigen::Vector3d v_O = viewpoint ? Eigen::Vector3d(O_T_W * *viewpoint) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d* vp = viewpoint && ref.outward ? &v_O : nullptr;
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
  Step step;
  const double max2 = max_dist * max_dist;
  for (const Eigen::Vector3d& p : world_points) {
    const Eigen::Vector3d x = O_T_W * p;
    const int k = ref.lookup.nearest(x);
    if (k < 0 || !faces(ref, k, vp)) continue;
    const Eigen::Vector3d& q = ref.points[static_cast<std::size_t>(k)];
    if ((x - q).squaredNorm() > max2) continue;
    const Eigen::Vector3d& n = ref.normals[static_cast<std::size_t>(k)];
    const double r = n.dot(x - q);
    // x' = x + w x x + v  =>  dr = (x x n) . w + n . v
    Eigen::Matrix<double, 6, 1> J;
    J.head<3>() = x.cross(n);
    J.tail<3>() = n;
    const double w = huber_weight(r, huber);
    H.noalias() += w * J * J.transpose();
    g.noalias() += w * J * r;
    ++step.used;
  }
  if (step.used < 6) return step;
  // A little damping keeps directions the view does not constrain (one face seen) from running off.
  H.diagonal().array() += 1e-6 * (H.trace() / 6.0 + 1e-9);
  const Eigen::Matrix<double, 6, 1> d = -H.ldlt().solve(g);
  if (!d.allFinite()) return step;
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  const double angle = d.head<3>().norm();
  if (angle > 0.0) D.linear() = Eigen::AngleAxisd(angle, d.head<3>() / angle).toRotationMatrix();
  D.translation() = d.tail<3>();
  O_T_W = D * O_T_W;
  step.translation = d.tail<3>().norm();
  step.rotation = angle;
  return step;
}

Eigen::Isometry3d HingeModel::W_T_O(double theta_rad) const {
  Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
  R.linear() = Eigen::AngleAxisd(theta_rad, axis).toRotationMatrix();
  R.translation() = point - R.linear() * point;
  return R * W_T_O0;
}

Step step_hinge(const PreparedReference& ref, const std::vector<Eigen::Vector3d>& world_points, const HingeModel& hinge,
                double& theta_rad, double max_dist, double huber, Viewpoint viewpoint) {
  const Eigen::Isometry3d O_T_W = hinge.W_T_O(theta_rad).inverse();
  const Eigen::Vector3d v_O = viewpoint ? Eigen::Vector3d(O_T_W * *viewpoint) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d* vp = viewpoint && ref.outward ? &v_O : nullptr;
  const Eigen::Matrix3d R_inv = Eigen::AngleAxisd(-theta_rad, hinge.axis).toRotationMatrix();
  const Eigen::Matrix3d O_R_W0 = hinge.W_T_O0.linear().transpose();
  double H = 0.0, g = 0.0;
  Step step;
  const double max2 = max_dist * max_dist;
  for (const Eigen::Vector3d& p : world_points) {
    const Eigen::Vector3d x = O_T_W * p;
    const int k = ref.lookup.nearest(x);
    if (k < 0 || !faces(ref, k, vp)) continue;
    const Eigen::Vector3d& q = ref.points[static_cast<std::size_t>(k)];
    if ((x - q).squaredNorm() > max2) continue;
    const Eigen::Vector3d& n = ref.normals[static_cast<std::size_t>(k)];
    const double r = n.dot(x - q);
    // x = O0_T_W * (Rot(-theta) (p - c) + c), so dx/dtheta = O0_R_W * (-(a x Rot(-theta)(p - c))).
    const Eigen::Vector3d dx = O_R_W0 * (-hinge.axis.cross(R_inv * (p - hinge.point)));
    const double J = n.dot(dx);
    const double w = huber_weight(r, huber);
    H += w * J * J;
    g += w * J * r;
    ++step.used;
  }
  if (step.used < 3 || !(H > 0.0)) return step;
  const double d = -g / H;
  theta_rad += d;
  step.rotation = std::abs(d);
  return step;
}

Fit evaluate_fit(const PreparedReference& ref, const std::vector<Eigen::Vector3d>& world_points,
                 const Eigen::Isometry3d& O_T_W, double inlier, Viewpoint viewpoint) {
  Fit fit;
  const Eigen::Vector3d v_O = viewpoint ? Eigen::Vector3d(O_T_W * *viewpoint) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d* vp = viewpoint && ref.outward ? &v_O : nullptr;
  if (world_points.empty()) return fit;
  const double in2 = inlier * inlier;
  double sum = 0.0, res2 = 0.0;
  std::size_t inliers = 0;
  for (const Eigen::Vector3d& p : world_points) {
    const Eigen::Vector3d x = O_T_W * p;
    const int k = ref.lookup.nearest(x);
    double d2 = in2;
    if (k >= 0 && faces(ref, k, vp)) {
      const Eigen::Vector3d e = x - ref.points[static_cast<std::size_t>(k)];
      d2 = std::min(in2, e.squaredNorm());
      if (e.squaredNorm() <= in2) {
        ++inliers;
        const double r = ref.normals[static_cast<std::size_t>(k)].dot(e);
        res2 += r * r;
      }
    }
    sum += d2;
  }
  const double n = static_cast<double>(world_points.size());
  fit.score = sum / (n * in2);
  fit.fitness = static_cast<double>(inliers) / n;
  fit.rmse = inliers > 0 ? std::sqrt(res2 / static_cast<double>(inliers)) : 0.0;
  return fit;
}

}  // namespace cbostm::pose_detail
