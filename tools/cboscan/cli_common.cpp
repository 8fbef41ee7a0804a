#include "cli_common.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/io/depth_image.hpp>
#include <cbostm/match/load_frame.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <ctime>

namespace cboscan {

void SensorPoseOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--robot", robot, "Robot that took the frame (its sensor extrinsic R_T_S comes from the site file)");
  cmd.add_option("--base-pose", base_pose,
                 "Robot base pose in the world, x,y,z,roll,pitch,yaw (m, deg); overrides the frame's VIEWPOINT")
      ->delimiter(',')
      ->expected(6);
  cmd.add_option("--sensor-pose", sensor_pose,
                 "Sensor pose in the world W_T_S, x,y,z,roll,pitch,yaw (m, deg); overrides the frame's VIEWPOINT")
      ->delimiter(',')
      ->expected(6)
      ->excludes("--base-pose");
}

Eigen::Isometry3d SensorPoseOptions::W_T_S(const cbostm::Site& site, const cbostm::Frame& frame) const {
  if (!sensor_pose.empty()) {
    if (!robot.empty()) (void)site.robot(robot);
    return cbostm::pose_from_xyz_rpy_deg({sensor_pose[0], sensor_pose[1], sensor_pose[2]},
                                         {sensor_pose[3], sensor_pose[4], sensor_pose[5]});
  }
  if (base_pose.empty()) {
    if (!robot.empty()) (void)site.robot(robot);  // an unknown robot is an error even when only tagging
    return frame.W_T_S;
  }
  if (robot.empty()) throw cbostm::Error("--base-pose needs --robot: the sensor's pose on the robot comes from the site file");
  return site.sensor_pose(robot, cbostm::pose_from_xyz_rpy_deg({base_pose[0], base_pose[1], base_pose[2]},
                                                                {base_pose[3], base_pose[4], base_pose[5]}));
}

void DepthImageOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--intrinsics", intrinsics,
                 "Camera of depth images: ROS camera_info YAML, Open3D or BOP JSON (default: camera_info.yaml "
                 "beside the image, then the robot's sensor.intrinsics in the site file)");
  cmd.add_option("--depth-scale", depth_scale, "Metres per unit of a depth image (default: the camera file's, the "
                                               "site's, else the convention's: 0.001, tum 0.0002, float 1)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--depth-convention", convention, "What depth pixels mean: linear, tum, sun, nyu (docs/file-formats.md)")
      ->check(CLI::IsMember({"linear", "tum", "sun", "nyu"}));
}

cbostm::Frame DepthImageOptions::read(const std::filesystem::path& path, const cbostm::Site& site,
                                      const std::string& robot) const {
  cbostm::DepthInput input;
  if (!intrinsics.empty()) input.camera = cbostm::read_camera_intrinsics(intrinsics);
  input.depth_scale = depth_scale;
  input.convention = cbostm::parse_depth_convention(convention);
  return cbostm::load_frame(path, input, &site, robot);
}

std::filesystem::path templates_dir(const std::string& option, const cbostm::Site& site) {
  if (!option.empty()) return option;
  return site.path.parent_path() / "templates";
}

std::string utc_now_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::vector<std::filesystem::path> expand_frame_paths(const std::vector<std::string>& args) {
  std::vector<std::filesystem::path> out;
  for (const auto& a : args) {
    std::error_code ec;
    if (std::filesystem::is_directory(a, ec)) {
      std::vector<std::filesystem::path> found;
      for (const auto& e : std::filesystem::recursive_directory_iterator(a, ec)) {
        const auto ext = e.path().extension();
        const bool frame = ext == ".pcd" || ext == ".ply" || cbostm::is_depth_image_path(e.path());
        if (e.is_regular_file() && frame) found.push_back(e.path());
      }
      if (found.empty()) {
        throw cbostm::Error(fmt::format("{}: no .pcd, .ply or depth image (.png, .tif, .tiff, .pgm) files in this directory", a));
      }
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else {
      out.emplace_back(a);
    }
  }
  return out;
}

}  // namespace cboscan
