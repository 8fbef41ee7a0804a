// Intrinsics files: ROS camera_info (camera_calibration's YAML, or a CameraInfo message echoed as
// YAML), Open3D's PinholeCameraIntrinsic JSON and BOP's camera JSON. JSON is read by yaml-cpp (a
// JSON document is YAML), so no JSON library is needed for these few keys.
#include <cbostm/core/error.hpp>
#include <cbostm/match/camera_intrinsics.hpp>

#include "match/intrinsics_yaml.hpp"

#include <fmt/core.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace cbostm {
namespace yaml {
namespace {

std::uint32_t pixels(const Reader& r, const YAML::Node& map, std::string_view key) {
  const YAML::Node n = r.required(map, key);
  const long v = r.as_integer(n, key);
  if (v <= 0 || v > std::numeric_limits<std::int32_t>::max()) r.fail(n, key, fmt::format("{} is not a positive image size", v));
  return static_cast<std::uint32_t>(v);
}

double positive(const Reader& r, const YAML::Node& map, std::string_view key) {
  const YAML::Node n = r.required(map, key);
  const double v = r.as_number(n, key);
  if (!(v > 0)) r.fail(n, key, fmt::format("{} must be > 0", v));
  return v;
}

// Nine numbers of a 3x3 matrix, row-major as given.
std::array<double, 9> matrix9(const Reader& r, const YAML::Node& list, std::string_view key) {
  if (!list.IsSequence() || list.size() != 9) {
    r.fail(list, key, fmt::format("expected 9 numbers (a 3x3 matrix), found {}",
                                  list.IsSequence() ? std::to_string(list.size()) + " entries" : "no list"));
  }
  std::array<double, 9> m{};
  for (std::size_t i = 0; i < 9; ++i) m[i] = r.as_number(list[i], key);
  return m;
}

// K = [fx s cx; 0 fy cy; 0 0 1] row-major; a skew or a last row other than 0 0 1 is not a pinhole
// camera this library's back-projection models.
PinholeIntrinsics from_row_major(const Reader& r, const YAML::Node& at, std::string_view key,
                                 const std::array<double, 9>& m, std::uint32_t width, std::uint32_t height) {
  if (m[1] != 0 || m[3] != 0 || m[6] != 0 || m[7] != 0 || m[8] != 1) {
    r.fail(at, key, "expected a pinhole camera matrix [fx 0 cx, 0 fy cy, 0 0 1] (no skew)");
  }
  if (!(m[0] > 0) || !(m[4] > 0)) r.fail(at, key, fmt::format("fx {} and fy {} must be > 0", m[0], m[4]));
  return {width, height, m[0], m[4], m[2], m[5]};
}

DepthCamera camera_info(const Reader& r, const YAML::Node& root) {
  const YAML::Node cm = r.required(root, "camera_matrix");
  if (!cm.IsMap()) r.fail(cm, "camera_matrix", "expected a map {rows: 3, cols: 3, data: [9 numbers]}");
  const YAML::Node rows = r.required(cm, "rows");
  const YAML::Node cols = r.required(cm, "cols");
  if (r.as_integer(rows, "camera_matrix.rows") != 3 || r.as_integer(cols, "camera_matrix.cols") != 3) {
    r.fail(rows, "camera_matrix", "expected rows: 3 and cols: 3");
  }
  const YAML::Node data = r.required(cm, "data");
  const auto m = matrix9(r, data, "camera_matrix.data");
  return {from_row_major(r, data, "camera_matrix.data", m, pixels(r, root, "image_width"), pixels(r, root, "image_height")),
          std::nullopt};
}

DepthCamera camera_info_message(const Reader& r, const YAML::Node& root, const char* k) {
  const YAML::Node list = r.required(root, k);
  const auto m = matrix9(r, list, k);
  return {from_row_major(r, list, k, m, pixels(r, root, "width"), pixels(r, root, "height")), std::nullopt};
}

DepthCamera open3d(const Reader& r, const YAML::Node& root) {
  const YAML::Node list = r.required(root, "intrinsic_matrix");
  const auto c = matrix9(r, list, "intrinsic_matrix");
  // Open3D writes the matrix column-major: transpose it.
  const std::array<double, 9> m = {c[0], c[3], c[6], c[1], c[4], c[7], c[2], c[5], c[8]};
  return {from_row_major(r, list, "intrinsic_matrix", m, pixels(r, root, "width"), pixels(r, root, "height")),
          std::nullopt};
}

DepthCamera bop(const Reader& r, const YAML::Node& root) {
  DepthCamera camera;
  camera.K = pinhole_from_map(r, root);
  if (const YAML::Node s = root["depth_scale"]; s.IsDefined()) {
    const double mm_per_unit = positive(r, root, "depth_scale");
    camera.depth_scale = mm_per_unit * 0.001;  // BOP gives millimetres per unit
  }
  return camera;
}

}  // namespace

PinholeIntrinsics pinhole_from_map(const Reader& r, const YAML::Node& map) {
  PinholeIntrinsics K;
  K.width = pixels(r, map, "width");
  K.height = pixels(r, map, "height");
  K.fx = positive(r, map, "fx");
  K.fy = positive(r, map, "fy");
  K.cx = r.number(map, "cx");
  K.cy = r.number(map, "cy");
  return K;
}

DepthCamera camera_from_yaml(const Reader& r, const YAML::Node& root) {
  if (!root.IsMap()) r.fail(root, "intrinsics", "expected a map of keys");
  if (root["camera_matrix"].IsDefined()) return camera_info(r, root);
  if (root["K"].IsDefined()) return camera_info_message(r, root, "K");
  if (root["k"].IsDefined()) return camera_info_message(r, root, "k");  // ROS 2 spells it k
  if (root["intrinsic_matrix"].IsDefined()) return open3d(r, root);
  if (root["fx"].IsDefined()) return bop(r, root);
  r.fail(root, "intrinsics",
         "no camera matrix found (expected camera_matrix [ROS camera_info], K [CameraInfo message], "
         "intrinsic_matrix [Open3D] or fx, fy, cx, cy [BOP])");
}

}  // namespace yaml

DepthCamera read_camera_intrinsics(const std::filesystem::path& path) {
  const yaml::Reader r(path);
  return yaml::camera_from_yaml(r, yaml::load_file(path));
}

}  // namespace cbostm
