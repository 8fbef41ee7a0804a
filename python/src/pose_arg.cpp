#include "pose_arg.hpp"

#include <cbostm/core/rotation.hpp>

#include <fmt/core.h>

#include <cmath>

namespace cbostm::python {

Eigen::Isometry3d pose_arg(const py::handle& pose, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(pose);
  if (!a) throw py::type_error(fmt::format("{}: expected a 4x4 matrix or six numbers x, y, z, roll, pitch, yaw", what));
  if (a.ndim() == 1 && a.shape(0) == 6) {
    const double* v = a.data();
    if (!std::isfinite(v[0] + v[1] + v[2] + v[3] + v[4] + v[5])) throw py::value_error(fmt::format("{}: not finite", what));
    return pose_from_xyz_rpy_deg({v[0], v[1], v[2]}, {v[3], v[4], v[5]});
  }
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw py::value_error(fmt::format("{}: expected a 4x4 matrix or six numbers x, y, z, roll, pitch, yaw (m, deg); "
                                      "got an array of shape {}",
                                      what, py::str(a.attr("shape")).cast<std::string>()));
  const Eigen::Matrix4d M = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(a.data());
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  // A scaled or sheared "rotation" would silently bend the areas; refuse it here.
  const bool rigid = M.allFinite() && M.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9) &&
                     (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0;
  if (!rigid) throw py::value_error(fmt::format("{}: not a rigid transform (rotation and translation, last row 0 0 0 1)", what));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

py::array_t<double> matrix_of(const Eigen::Isometry3d& T) {
  py::array_t<double> out({4, 4});
  auto m = out.mutable_unchecked<2>();
  for (py::ssize_t r = 0; r < 4; ++r)
    for (py::ssize_t c = 0; c < 4; ++c) m(r, c) = T.matrix()(r, c);
  return out;
}

Eigen::Isometry3d sensor_pose_arg(const Site* site, const py::handle& W_T_S, const std::optional<std::string>& robot,
                                  const py::handle& base_pose, const Eigen::Isometry3d& fallback) {
  if (site && robot) (void)site->robot(*robot);  // an unknown robot is an error, as in cboscan
  if (!W_T_S.is_none()) {
    if (!base_pose.is_none()) throw py::value_error("give W_T_S or base_pose, not both");
    return pose_arg(W_T_S, "W_T_S");
  }
  if (base_pose.is_none()) return fallback;
  if (!site || !robot)
    throw py::value_error("base_pose needs robot: the sensor's pose on the robot comes from the site file");
  return site->sensor_pose(*robot, pose_arg(base_pose, "base_pose"));
}

}  // namespace cbostm::python
