#pragma once
// What several subcommands share: where the sensor was, where the templates live.
#include <cbostm/core/frame.hpp>
#include <cbostm/match/site.hpp>

#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cboscan {

// --robot NAME --base-pose x,y,z,roll,pitch,yaw (metres, degrees): W_T_S = W_T_R * R_T_S.
struct SensorPoseOptions {
  std::string robot;
  std::vector<double> base_pose;  // empty = use the frame's VIEWPOINT

  void add_to(CLI::App& cmd);
  // The sensor pose to register `frame` with.
  [[nodiscard]] Eigen::Isometry3d W_T_S(const cbostm::Site& site, const cbostm::Frame& frame) const;
};

// The template store: --templates, or templates/ beside the site file.
[[nodiscard]] std::filesystem::path templates_dir(const std::string& option, const cbostm::Site& site);

// Current time as ISO 8601 UTC, e.g. 2026-12-12T16:40:00Z.
[[nodiscard]] std::string utc_now_iso8601();

// Frames given on the command line: files as they are, directories expanded to their *.pcd/*.ply (sorted).
[[nodiscard]] std::vector<std::filesystem::path> expand_frame_paths(const std::vector<std::string>& args);

}  // namespace cboscan
