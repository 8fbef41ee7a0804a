#pragma once
// A depth camera's pinhole intrinsics from a file: a ROS camera_info YAML, an Open3D or a BOP
// camera JSON. Here beside the site file because both are read with the same YAML reader (JSON is
// YAML) and the same messages. See docs/file-formats.md, "Intrinsics".
#include <cbostm/io/depth_image.hpp>

#include <filesystem>
#include <optional>

namespace cbostm {

// depth_scale (metres per unit) when the file gives one: BOP's depth_scale, which is millimetres
// per unit, converted.
struct DepthCamera {
  PinholeIntrinsics K;
  std::optional<double> depth_scale;
};

// Reads intrinsics from .yaml/.yml (ROS camera_info as camera_calibration writes it: image_width,
// image_height, camera_matrix {rows: 3, cols: 3, data: [fx 0 cx 0 fy cy 0 0 1]}; or a CameraInfo
// message as `rostopic echo` prints it: width, height, K) or .json (Open3D: width, height,
// intrinsic_matrix, column-major; BOP: width, height, fx, fy, cx, cy, depth_scale). Distortion is
// ignored: depth images are taken as rectified, as ROS's depth_image_proc does. Throws
// cbostm::Error "FILE:LINE: KEY: what is wrong".
[[nodiscard]] DepthCamera read_camera_intrinsics(const std::filesystem::path& path);

}  // namespace cbostm
