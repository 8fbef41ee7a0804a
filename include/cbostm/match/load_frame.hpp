#pragma once
// Any frame file as a Frame: PCD and PLY as read_frame reads them; a depth image (.png, .tif,
// .tiff, .pgm) through its camera, found in this order: given by the caller, an intrinsics file
// beside the image (camera_info.yaml, then camera.json), the robot's sensor entry in the site file.
// See docs/file-formats.md, "Depth images".
#include <cbostm/core/frame.hpp>
#include <cbostm/io/depth_camera.hpp>
#include <cbostm/match/camera_intrinsics.hpp>
#include <cbostm/match/site.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace cbostm {

struct DepthInput {
  std::optional<DepthCamera> camera;  // e.g. from --intrinsics; unset = beside the image, then the site
  std::optional<double> depth_scale;  // metres per unit; beats the camera file's and the site's
  DepthConvention convention = DepthConvention::linear;
};

// The intrinsics files looked for beside a depth image, in order.
inline constexpr const char* kBesideIntrinsics[] = {"camera_info.yaml", "camera.json"};

// Throws cbostm::Error naming the file: as read_frame and read_depth_frame do, and when a depth
// image has no camera anywhere ("needs intrinsics: ...", listing the three ways to give them).
// `site` and `robot` may be null/empty.
[[nodiscard]] Frame load_frame(const std::filesystem::path& path, const DepthInput& depth, const Site* site,
                               const std::string& robot);

}  // namespace cbostm
