#pragma once
// Reading and writing depth frames: PCD (ascii, binary, binary_compressed) and PLY (ascii,
// binary_little_endian, binary_big_endian). Every byte of input is parsed by our own readers,
// within limits checked before anything is allocated; PCL's readers never see the input. Nothing
// of PCL shows here.
#include <cbostm/core/frame.hpp>

#include <cstdint>
#include <filesystem>
#include <string_view>

namespace cbostm {

// Upper bounds a file must stay within before the reader allocates anything for it. The defaults
// hold any depth frame from 640x480 to 1920x1080 with room to spare, and model clouds of up to 20
// million points; a user who needs more raises them here or through the environment variables
// named below (read by from_environment, which read_frame(path) uses).
struct ReadLimits {
  std::uint64_t max_points = 20'000'000;               // CBOSTM_READ_MAX_POINTS
  std::uint64_t max_data_bytes = 1ull << 30;           // CBOSTM_READ_MAX_DATA_BYTES: data section, decompressed
  std::uint64_t max_header_bytes = 1ull << 20;         // CBOSTM_READ_MAX_HEADER_BYTES
  std::uint64_t max_header_lines = 10'000;             // CBOSTM_READ_MAX_HEADER_LINES
  std::uint64_t max_fields = 1'000;                    // CBOSTM_READ_MAX_FIELDS: PCD fields, PLY properties

  // The defaults above, each replaced by its environment variable when that is set. Throws
  // cbostm::Error naming the variable when its value is not a positive integer.
  [[nodiscard]] static ReadLimits from_environment();
};

// Reads a .pcd or .ply file. x, y and z may sit at any offset among other fields (label, rgb,
// normals, padding). Throws cbostm::Error naming the file (and the header line where it can) for
// a missing, truncated or malformed file, one without float x/y/z fields, or one beyond `limits`.
// NaN/Inf points are kept as NaN so organised frames keep their shape; the crop drops them.
// A depth image (.png, .tif, .tiff, .pgm) is refused: it needs intrinsics (depth_camera.hpp).
[[nodiscard]] Frame read_frame(const std::filesystem::path& path);
[[nodiscard]] Frame read_frame(const std::filesystem::path& path, const ReadLimits& limits);

// The same from bytes already in memory (a network message, a fuzzer's input). `name` is used in
// messages and as Frame::source; its extension (.pcd or .ply) picks the reader.
[[nodiscard]] Frame read_frame_from_bytes(std::string_view bytes, const std::filesystem::path& name,
                                          const ReadLimits& limits = {});

enum class PcdEncoding { ascii, binary, binary_compressed };

// Writes an organised (or unorganised) frame as PCD with fields x y z and VIEWPOINT = W_T_S.
// Atomic: the file appears complete or not at all.
void write_pcd(const std::filesystem::path& path, const Frame& frame,
               PcdEncoding encoding = PcdEncoding::binary_compressed);

}  // namespace cbostm
