// The pose and angle of a truth sidecar (include/cbostm/eval/pose_truth.hpp).
#include <cbostm/eval/pose_truth.hpp>

#include "match/yaml_util.hpp"

#include <cbostm/core/rotation.hpp>

namespace cbostm {

std::filesystem::path truth_sidecar_of(const std::filesystem::path& frame) {
  std::filesystem::path p = frame;
  p.replace_extension(".truth.yaml");
  return p;
}

PoseTruth read_pose_truth(const std::filesystem::path& truth_yaml) {
  PoseTruth truth;
  std::error_code ec;
  if (!std::filesystem::exists(truth_yaml, ec)) return truth;
  const YAML::Node root = yaml::load_file(truth_yaml);
  const yaml::Reader r(truth_yaml);
  if (root.IsNull()) return truth;  // an empty sidecar says nothing
  if (!root.IsMap()) r.fail(root, "truth", "expected a map of keys (object, label, pose, angle, ...)");
  auto pose_at = [&](const char* key) -> std::optional<Eigen::Isometry3d> {
    const YAML::Node pose = root[key];
    if (!pose.IsDefined()) return std::nullopt;
    r.expect_map(pose, key, {"xyz", "rpy"});
    return pose_from_xyz_rpy_deg(r.vec3(pose, "xyz"), r.vec3(pose, "rpy"));
  };
  truth.W_T_O = pose_at("pose");
  truth.W_T_S = pose_at("sensor_pose");
  truth.W_T_R = pose_at("base_pose");
  if (root["robot"].IsDefined()) truth.robot = r.string(root, "robot");
  if (root["angle"].IsDefined()) truth.angle_deg = r.number(root, "angle");
  return truth;
}

}  // namespace cbostm
