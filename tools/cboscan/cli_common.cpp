#include "cli_common.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>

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
}

Eigen::Isometry3d SensorPoseOptions::W_T_S(const cbostm::Site& site, const cbostm::Frame& frame) const {
  if (base_pose.empty()) {
    if (!robot.empty()) (void)site.robot(robot);  // an unknown robot is an error even when only tagging
    return frame.W_T_S;
  }
  if (robot.empty()) throw cbostm::Error("--base-pose needs --robot: the sensor's pose on the robot comes from the site file");
  return site.sensor_pose(robot, cbostm::pose_from_xyz_rpy_deg({base_pose[0], base_pose[1], base_pose[2]},
                                                                {base_pose[3], base_pose[4], base_pose[5]}));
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
        if (e.is_regular_file() && (ext == ".pcd" || ext == ".ply")) found.push_back(e.path());
      }
      if (found.empty()) throw cbostm::Error(fmt::format("{}: no .pcd or .ply files in this directory", a));
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else {
      out.emplace_back(a);
    }
  }
  return out;
}

}  // namespace cboscan
