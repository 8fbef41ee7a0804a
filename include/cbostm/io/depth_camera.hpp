#pragma once
// From a depth image file to an organised frame: the camera's intrinsics (read_camera_intrinsics in
// cbostm/match/camera_intrinsics.hpp, the site's robot entry, or given in code), the depth scale and
// the dataset's convention for what a pixel value means. See docs/file-formats.md, "Depth images".
#include <cbostm/core/frame.hpp>
#include <cbostm/io/depth_image.hpp>
#include <cbostm/io/frame_io.hpp>

#include <filesystem>
#include <optional>
#include <string_view>

namespace cbostm {

// What a stored value means.
enum class DepthConvention {
  linear,  // metres = value * depth_scale (default scale 0.001: ROS 16UC1 millimetres; float: metres)
  tum,     // linear, default scale 1/5000 (TUM RGB-D)
  sun,     // SUN RGB-D: the 16 bits rotated, millimetres = (v >> 3) | (v << 13)
  nyu,     // NYU Depth v2 raw PGM: Kinect disparity stored little-endian (against the Netpbm spec),
           // metres = 351.3 / (1092.5 - v); no depth scale
};

// "linear", "tum", "sun", "nyu"; throws cbostm::Error listing them for anything else.
[[nodiscard]] DepthConvention parse_depth_convention(std::string_view name);

struct DepthReading {
  PinholeIntrinsics K;
  std::optional<double> depth_scale;  // metres per unit; unset = the convention's default
  DepthConvention convention = DepthConvention::linear;
};

// read_depth_image, then the convention, then depth_to_frame. Frame::source is the path.
[[nodiscard]] Frame read_depth_frame(const std::filesystem::path& path, const DepthReading& reading);
[[nodiscard]] Frame read_depth_frame(const std::filesystem::path& path, const DepthReading& reading,
                                     const ReadLimits& limits);
[[nodiscard]] Frame read_depth_frame_from_bytes(std::string_view bytes, const std::filesystem::path& name,
                                                const DepthReading& reading, const ReadLimits& limits = {});

// The pixels of `image` turned into linear depth per the convention (sun: rotated back, u16 in
// host order; nyu: bytes swapped, disparity to f32 metres); linear and tum images are returned as they are.
[[nodiscard]] DepthImage apply_depth_convention(DepthImage image, DepthConvention convention);

}  // namespace cbostm
