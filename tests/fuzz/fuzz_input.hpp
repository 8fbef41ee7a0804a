#pragma once
// One fuzzer input through one reader: the same call for the libFuzzer targets and the corpus
// replay, so a crash found by one is reproduced by the other.
#include <cbostm/core/frame.hpp>
#include <cbostm/io/frame_io.hpp>

#include <cstdint>
#include <string>
#include <string_view>

namespace cbostm::fuzz {

// Limits small enough that a fuzzer's short input claiming a huge cloud is refused quickly.
[[nodiscard]] ReadLimits fuzz_limits();

// Aborts for a frame that breaks Frame's invariants (shape, normals, NaN in some coordinates only).
void check_frame(const Frame& frame);

// Reads `bytes` as a frame file of `format` ("pcd" or "ply"), or as a depth image ("png", "tiff",
// "pgm") back-projected with fixed intrinsics of the image's size, in memory. Returns normally for a
// frame or a cbostm::Error; any other exception is a finding and is thrown on; a frame that
// breaks Frame's invariants aborts.
void read_frame_input(std::string_view bytes, const std::string& format);

// Reads `bytes` as a site file ("site"), a template file ("template") or a predictions CSV
// ("predictions"). These readers take a path: the bytes are written to one temporary file per
// process first. Returns normally for a result or a cbostm::Error.
void read_file_input(std::string_view bytes, const std::string& format);

// Reads `bytes` as a ROS bag (written to one temporary file per process, as rosbag_storage reads
// files): every message of every PointCloud2 and Image topic. Returns normally for frames,
// refusals or a cbostm::Error; any other exception is thrown on.
void read_bag_input(std::string_view bytes);

// fuzz_bag_messages's first byte, modulo kBagMessageReaders: which of cbostm's own bag readers
// gets the rest (a whole bag for `records`, one serialized message for the others).
enum class BagMessageReader : std::uint8_t { records, point_cloud2, image, compressed_image, camera_info, tf_message };
inline constexpr std::uint8_t kBagMessageReaders = 6;

// The bytes after the first through that reader, in memory (built with ROS only). Returns normally
// for a result or a cbostm::Error; any other exception is thrown on; a bad frame aborts.
void read_bag_message_input(std::string_view bytes);

[[nodiscard]] inline bool is_depth_format(const std::string& format) {
  return format == "png" || format == "tiff" || format == "pgm";
}
[[nodiscard]] inline bool is_frame_format(const std::string& format) {
  return format == "pcd" || format == "ply" || is_depth_format(format);
}

}  // namespace cbostm::fuzz
