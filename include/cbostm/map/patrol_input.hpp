#pragma once
// What the patrol needs to know about a frame besides its points: when it was taken, by which robot,
// from where, and (for synthetic or hand-labelled frames) what it truly shows. Rules in
// docs/patrol.md:
//   stamp: the sidecar's `stamp:`, else a time in the file name, else the file's mtime;
//   robot: the sidecar's `robot:`, else the caller's default (--robot), else a file-name prefix
//          "<robot>_" naming a site robot;
//   base pose: the sidecar's `base_pose: {xyz, rpy}` (W_T_R) with the robot's extrinsic, else VIEWPOINT.
// The sidecar of NAME.pcd is NAME.truth.yaml, else NAME.yaml.
#include <Eigen/Geometry>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cbostm {

enum class StampSource { sidecar, file_name, mtime };
[[nodiscard]] const char* to_string(StampSource s);

struct PatrolFrameInfo {
  std::filesystem::path path;
  std::filesystem::path sidecar;  // empty if none
  double stamp = 0.0;             // [s since the Unix epoch]
  StampSource stamp_source = StampSource::mtime;
  std::string robot;                            // from the sidecar; empty if it does not say
  std::optional<Eigen::Isometry3d> base_pose;  // W_T_R from the sidecar
  std::string truth_object;                     // sidecar `object:` and `label:`, for metrics
  std::string truth_label;
};

// The sidecar of a frame, if one exists.
[[nodiscard]] std::optional<std::filesystem::path> frame_sidecar(const std::filesystem::path& frame);

// A time in a file name: a basic ISO 8601 UTC time ("frame_20121214T142255.814212.pcd"), or Unix
// seconds as the last '_'-separated part of the stem ("r1_1765540800.250.pcd", "1765540800.250.pcd",
// nine or more integer digits).
[[nodiscard]] std::optional<double> stamp_from_file_name(const std::filesystem::path& frame);

// Reads the sidecar (if any) and settles the stamp. Throws cbostm::Error naming the sidecar, line
// and key for a malformed one; unknown keys are allowed (truth files carry more).
[[nodiscard]] PatrolFrameInfo read_patrol_frame_info(const std::filesystem::path& frame);

// The frames (.pcd, .ply, depth images) of the inputs (files, or directories searched recursively), in time order
// (stamp, then path). A frame whose sidecar cannot be read is not dropped: it comes back in
// `refused` with the reason, for the caller to log and record.
struct PatrolFrameList {
  std::vector<PatrolFrameInfo> frames;
  std::vector<std::pair<std::filesystem::path, std::string>> refused;
};
[[nodiscard]] PatrolFrameList list_patrol_frames(const std::vector<std::filesystem::path>& inputs);

// Is `path` a frame file the patrol reads (.pcd, .ply, or a depth image .png .tif .tiff .pgm)?
[[nodiscard]] bool is_frame_file(const std::filesystem::path& path);

}  // namespace cbostm
