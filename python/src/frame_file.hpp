#pragma once
// Frame files (.pcd, .ply, depth images with their camera) as cboscan reads them, for
// Inspector.inspect_file, record and cbostm.read_frame.
#include <cbostm/core/frame.hpp>
#include <cbostm/match/site.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace cbostm::python {

// The options of cboscan's --intrinsics, --depth-scale, --depth-convention and --robot.
struct FrameFileOptions {
  std::optional<std::filesystem::path> intrinsics;
  std::optional<double> depth_scale;
  std::string depth_convention = "linear";
  std::optional<std::string> robot;
};

// load_frame (cbostm/match/load_frame.hpp) without the GIL; `site` may be null. Frame::source is
// the path as given, as cboscan names frames.
[[nodiscard]] Frame read_frame_file(const std::filesystem::path& path, const FrameFileOptions& options, const Site* site);

}  // namespace cbostm::python
