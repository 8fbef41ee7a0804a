#pragma once
// Poses between Python and Eigen: a 4x4 homogeneous matrix (numpy or nested sequences), or six
// numbers x, y, z, roll, pitch, yaw in metres and degrees as cboscan's --sensor-pose takes them.
#include <cbostm/match/site.hpp>

#include <Eigen/Geometry>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>

namespace cbostm::python {

namespace py = pybind11;

// Throws ValueError naming `what` for anything but a rigid transform in either form.
[[nodiscard]] Eigen::Isometry3d pose_arg(const py::handle& pose, const char* what);
// The 4x4 matrix of `T`, as a new float64 array.
[[nodiscard]] py::array_t<double> matrix_of(const Eigen::Isometry3d& T);

// W_T_S the way cboscan's --sensor-pose / --robot --base-pose give it: W_T_S if not None; else
// site.sensor_pose(robot, base_pose) with both; else `fallback` (the frame's own pose).
[[nodiscard]] Eigen::Isometry3d sensor_pose_arg(const Site* site, const py::handle& W_T_S, const std::optional<std::string>& robot,
                                                const py::handle& base_pose, const Eigen::Isometry3d& fallback);

}  // namespace cbostm::python
