#pragma once
// The header of a PCD file, parsed and checked by us before PCL sees the file, so that a bad
// header is refused with the line and key that are wrong (PCL only prints a console warning).
#include <cbostm/io/frame_io.hpp>

#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cbostm::io {

enum class PcdData { ascii, binary, binary_compressed };

struct PcdField {
  std::string name;
  unsigned size = 4;        // bytes of one element: 1, 2, 4 or 8
  char type = 'F';          // 'I', 'U' or 'F' (upper case)
  unsigned count = 1;       // elements per point
  std::size_t offset = 0;   // byte offset inside one binary point
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  std::uint64_t points = 0;
  // VIEWPOINT tx ty tz qw qx qy qz as a pose; identity when the file has none (PCD v0.5/0.6).
  Eigen::Isometry3d viewpoint = Eigen::Isometry3d::Identity();
  PcdData data = PcdData::ascii;
  std::size_t point_step = 0;    // sum of size * count over the fields
  std::uint64_t data_bytes = 0;  // POINTS x point_step, binary data (checked against the limits)
  std::size_t data_offset = 0;   // first byte after the DATA line
  int data_line = 0;             // 1-based line number of the DATA line
  std::size_t x = 0, y = 0, z = 0;  // indices into fields
  // normal_x/y/z, when all three are present (then F and COUNT 1); a partial set is not normals.
  bool has_normals = false;
  std::size_t nx = 0, ny = 0, nz = 0;  // indices into fields, when has_normals
  // Values per ascii data line (sum of COUNT).
  [[nodiscard]] std::size_t values_per_point() const;
};

// Parses the header at the start of `text` (the first bytes of a file of `file_size` bytes).
// `name` is used in messages: "<name>: header line N: KEY: what is wrong". Throws cbostm::Error,
// also for a header or a cloud beyond `limits`.
[[nodiscard]] PcdHeader parse_pcd_header(std::string_view text, std::uint64_t file_size, const std::string& name,
                                         const ReadLimits& limits);

}  // namespace cbostm::io
