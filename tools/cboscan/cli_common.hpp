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

// --robot NAME --base-pose x,y,z,roll,pitch,yaw (metres, degrees): W_T_S = W_T_R * R_T_S; or
// --sensor-pose x,y,z,roll,pitch,yaw: W_T_S itself.
struct SensorPoseOptions {
  std::string robot;
  std::vector<double> base_pose;    // empty = use the frame's VIEWPOINT
  std::vector<double> sensor_pose;  // empty = from --base-pose or the frame

  void add_to(CLI::App& cmd);
  // The sensor pose to register `frame` with.
  [[nodiscard]] Eigen::Isometry3d W_T_S(const cbostm::Site& site, const cbostm::Frame& frame) const;
};

// --intrinsics FILE --depth-scale S --depth-convention NAME: how a depth image becomes a frame.
struct DepthImageOptions {
  std::string intrinsics;
  std::optional<double> depth_scale;
  std::string convention = "linear";

  void add_to(CLI::App& cmd);
  // The frame of any frame file (.pcd, .ply, or a depth image with its camera; see load_frame).
  [[nodiscard]] cbostm::Frame read(const std::filesystem::path& path, const cbostm::Site& site,
                                   const std::string& robot) const;
};

// The template store: --templates, or templates/ beside the site file.
[[nodiscard]] std::filesystem::path templates_dir(const std::string& option, const cbostm::Site& site);

// Current time as ISO 8601 UTC, e.g. 2026-12-12T16:40:00Z.
[[nodiscard]] std::string utc_now_iso8601();

// Frames given on the command line: files as they are, directories expanded to their *.pcd, *.ply
// and depth images (*.png, *.tif, *.tiff, *.pgm), sorted.
[[nodiscard]] std::vector<std::filesystem::path> expand_frame_paths(const std::vector<std::string>& args);

}  // namespace cboscan
