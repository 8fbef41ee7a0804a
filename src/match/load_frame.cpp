// load_frame: which reader, and for a depth image which camera and depth scale.
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/match/load_frame.hpp>

#include "io/message_text.hpp"

#include <fmt/core.h>

#include <system_error>

namespace cbostm {
namespace {

std::optional<DepthCamera> camera_beside(const std::filesystem::path& image) {
  for (const char* name : kBesideIntrinsics) {
    const std::filesystem::path file = image.parent_path() / name;
    std::error_code ec;
    if (std::filesystem::exists(file, ec)) return read_camera_intrinsics(file);
  }
  return std::nullopt;
}

const RobotSpec* robot_of(const Site* site, const std::string& robot) {
  if (site == nullptr || robot.empty()) return nullptr;
  return &site->robot(robot);
}

}  // namespace

Frame load_frame(const std::filesystem::path& path, const DepthInput& depth, const Site* site,
                 const std::string& robot) {
  const RobotSpec* spec = robot_of(site, robot);
  if (!is_depth_image_path(path)) {
    // An organised cloud's camera, where the caller or the robot's entry gives one (frame_camera
    // checks it against the points before the areas are projected with it).
    Frame frame = read_frame(path);
    if (frame.organised()) {
      if (depth.camera) frame.intrinsics = depth.camera->K;
      else if (spec != nullptr && spec->intrinsics) frame.intrinsics = *spec->intrinsics;
    }
    return frame;
  }
  std::optional<DepthCamera> camera = depth.camera ? depth.camera : camera_beside(path);
  if (!camera && spec != nullptr && spec->intrinsics) camera = DepthCamera{*spec->intrinsics, spec->depth_scale};
  if (!camera) {
    throw Error(fmt::format(
        "{}: a depth image needs intrinsics: give --intrinsics FILE, put {} beside it, or set "
        "robots.<name>.sensor.intrinsics in the site file{}",
        io::display_name(path.string()), kBesideIntrinsics[0], robot.empty() ? " (and name the robot)" : ""));
  }
  DepthReading reading;
  reading.K = camera->K;
  reading.convention = depth.convention;
  reading.depth_scale = depth.depth_scale ? depth.depth_scale : camera->depth_scale;
  if (!reading.depth_scale && spec != nullptr) reading.depth_scale = spec->depth_scale;
  return read_depth_frame(path, reading);
}

}  // namespace cbostm
