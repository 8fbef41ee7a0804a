#pragma once
// Pinhole intrinsics from parsed YAML (or JSON, which yaml-cpp reads as YAML): the shared part of
// read_camera_intrinsics and the site file's robot entry.
#include <cbostm/match/camera_intrinsics.hpp>

#include "match/yaml_util.hpp"

namespace cbostm::yaml {

// The camera in `root`, whichever of the formats of read_camera_intrinsics it is (told apart by
// their keys: camera_matrix, K, intrinsic_matrix, fx).
[[nodiscard]] DepthCamera camera_from_yaml(const Reader& r, const YAML::Node& root);

// A site file's `intrinsics: {width, height, fx, fy, cx, cy}` map.
[[nodiscard]] PinholeIntrinsics pinhole_from_map(const Reader& r, const YAML::Node& map);

}  // namespace cbostm::yaml
