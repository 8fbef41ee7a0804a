#pragma once
// One fuzzer input through one reader: the same call for the libFuzzer targets and the corpus
// replay, so a crash found by one is reproduced by the other.
#include <string>
#include <string_view>

namespace cbostm::fuzz {

// Reads `bytes` as a frame file of `format` ("pcd" or "ply"), or as a depth image ("png", "tiff",
// "pgm") back-projected with fixed intrinsics of the image's size, in memory. Returns normally for a
// frame or a cbostm::Error; any other exception is a finding and is thrown on; a frame that
// breaks Frame's invariants aborts.
void read_frame_input(std::string_view bytes, const std::string& format);

// Reads `bytes` as a site file ("site"), a template file ("template") or a predictions CSV
// ("predictions"). These readers take a path: the bytes are written to one temporary file per
// process first. Returns normally for a result or a cbostm::Error.
void read_file_input(std::string_view bytes, const std::string& format);

[[nodiscard]] inline bool is_depth_format(const std::string& format) {
  return format == "png" || format == "tiff" || format == "pgm";
}
[[nodiscard]] inline bool is_frame_format(const std::string& format) {
  return format == "pcd" || format == "ply" || is_depth_format(format);
}

}  // namespace cbostm::fuzz
