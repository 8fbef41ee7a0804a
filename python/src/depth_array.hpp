#pragma once
// A depth image in a numpy array (H x W uint16 or float32) and its camera, as the organised frame
// cbostm::depth_to_frame makes of it.
#include <cbostm/core/frame.hpp>
#include <cbostm/match/camera_intrinsics.hpp>

#include <pybind11/pybind11.h>

#include <optional>
#include <string>

namespace cbostm::python {

namespace py = pybind11;

// The camera as Python gives it: a path to a camera file (read_camera_intrinsics), a dict with fx,
// fy, cx, cy (and optionally width, height), a sequence (fx, fy, cx, cy), or an object with
// attributes fx, fy, cx, cy. Width and height not given are the image's.
[[nodiscard]] DepthCamera camera_arg(const py::handle& intrinsics, std::uint32_t width, std::uint32_t height);

// The depth pixels are read in place when each row is contiguous (float64 is copied to float32,
// other layouts made contiguous); the frame's points are new memory. depth_scale unset: the camera
// file's, else 0.001 for uint16 (millimetres), 1 for float (metres). TypeError for other dtypes,
// ValueError for other shapes; cbostm::Error (naming `source`) for a camera that does not fit.
[[nodiscard]] Frame depth_arg(const py::handle& depth, const py::handle& intrinsics, std::optional<double> depth_scale,
                              const std::string& source);

}  // namespace cbostm::python
