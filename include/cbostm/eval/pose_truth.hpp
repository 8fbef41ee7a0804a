#pragma once
// The pose part of a frame's truth sidecar (NAME.truth.yaml, as `cboscan synth` writes it):
//   pose: { xyz: [x, y, z], rpy: [roll, pitch, yaw] }   W_T_O of the object (m, deg, R = Rz*Ry*Rx)
//   angle: deg                                           opening angle of a hinged object
//   sensor_pose: { xyz: [...], rpy: [...] }              the true W_T_S the frame was taken from
//   robot: NAME, base_pose: { xyz: [...], rpy: [...] }   where the robot believed it was (W_T_R)
// Other keys are allowed and ignored (the sidecar carries the label, ...).
#include <Eigen/Geometry>

#include <filesystem>
#include <optional>
#include <string>

namespace cbostm {

struct PoseTruth {
  std::optional<Eigen::Isometry3d> W_T_O;
  std::optional<double> angle_deg;
  std::optional<Eigen::Isometry3d> W_T_S;  // true sensor pose (simulated frames), unlike the believed VIEWPOINT
  // The robot and its believed base pose: a depth image's sensor pose, which it does not carry itself.
  std::string robot;
  std::optional<Eigen::Isometry3d> W_T_R;
  // No pose and no angle to score against (a sensor pose alone is not a truth to score).
  [[nodiscard]] bool empty() const { return !W_T_O && !angle_deg; }
};

// NAME.truth.yaml beside NAME.pcd (or NAME.ply).
[[nodiscard]] std::filesystem::path truth_sidecar_of(const std::filesystem::path& frame);

// Reads `pose:`, `angle:`, `sensor_pose:`, `robot:` and `base_pose:` of a truth sidecar. A missing file gives an empty PoseTruth; a file that
// is not a YAML map, or a malformed pose or angle, throws cbostm::Error naming the file, line and key.
[[nodiscard]] PoseTruth read_pose_truth(const std::filesystem::path& truth_yaml);

}  // namespace cbostm
