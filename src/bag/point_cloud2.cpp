#include <cbostm/bag/message_frames.hpp>

#include <cbostm/core/error.hpp>

#include "io/checked_size.hpp"
#include "io/message_text.hpp"
#include "io/read_limits.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace cbostm::bag {
namespace {

struct Coordinate {
  std::uint32_t offset = 0;
  bool is_double = false;
};

Coordinate find_coordinate(const CloudMessage& cloud, const char* axis, const std::string& name) {
  const auto f = std::find_if(cloud.fields.begin(), cloud.fields.end(), [&](const PointField& p) { return p.name == axis; });
  if (f == cloud.fields.end()) {
    std::string names;
    for (const auto& p : cloud.fields) names += (names.empty() ? "" : ", ") + io::quote_value(p.name);
    throw Error(fmt::format("{}: PointCloud2 has no field '{}' (fields: {})", name, axis, names.empty() ? "none" : names));
  }
  if (f->datatype != PointFieldType::float32 && f->datatype != PointFieldType::float64)
    throw Error(fmt::format("{}: PointCloud2 field '{}' has datatype {}; x, y and z must be FLOAT32 (7) or FLOAT64 (8)",
                            name, axis, static_cast<int>(f->datatype)));
  if (f->count != 1)
    throw Error(fmt::format("{}: PointCloud2 field '{}' has count {}; expected 1", name, axis, f->count));
  const Coordinate c{f->offset, f->datatype == PointFieldType::float64};
  const std::uint64_t end = std::uint64_t{c.offset} + (c.is_double ? 8 : 4);
  if (end > cloud.point_step)
    throw Error(fmt::format("{}: PointCloud2 field '{}' at offset {} runs past point_step {}", name, axis, c.offset,
                            cloud.point_step));
  return c;
}

float read_coordinate(const std::uint8_t* p, const Coordinate& c, bool swap) {
  double v = 0.0;
  if (c.is_double) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, p + c.offset, 8);
    if (swap) bits = __builtin_bswap64(bits);
    v = std::bit_cast<double>(bits);
  } else {
    std::uint32_t bits = 0;
    std::memcpy(&bits, p + c.offset, 4);
    if (swap) bits = __builtin_bswap32(bits);
    v = std::bit_cast<float>(bits);
  }
  // Inf, and doubles beyond float, read as no return, like the PCD reader's non-finite points.
  if (!std::isfinite(v) || std::abs(v) > std::numeric_limits<float>::max()) return std::numeric_limits<float>::quiet_NaN();
  return static_cast<float>(v);
}

}  // namespace

Frame cloud_to_frame(const CloudMessage& cloud, const std::string& name, const ReadLimits& limits) {
  if (cloud.fields.size() > limits.max_fields)
    throw Error(fmt::format("{}: PointCloud2 has {} fields, {}", name, cloud.fields.size(),
                            io::beyond_limit(io::Limit::fields, limits.max_fields)));
  const auto points = io::checked_mul(cloud.width, cloud.height);
  if (!points || *points > limits.max_points)
    throw Error(fmt::format("{}: PointCloud2 of {} x {} points, {}", name, cloud.width, cloud.height,
                            io::beyond_limit(io::Limit::points, limits.max_points)));
  const Coordinate x = find_coordinate(cloud, "x", name);
  const Coordinate y = find_coordinate(cloud, "y", name);
  const Coordinate z = find_coordinate(cloud, "z", name);
  const std::uint64_t row_bytes = std::uint64_t{cloud.width} * cloud.point_step;
  if (cloud.row_step < row_bytes)
    throw Error(fmt::format("{}: PointCloud2 row_step {} is less than width {} x point_step {}", name, cloud.row_step,
                            cloud.width, cloud.point_step));
  const std::uint64_t needed = std::uint64_t{cloud.row_step} * cloud.height;
  if (cloud.data.size() < needed)
    throw Error(fmt::format("{}: PointCloud2 data has {} bytes; {} x {} rows of row_step {} need {}", name,
                            cloud.data.size(), cloud.height, cloud.width, cloud.row_step, needed));

  Frame frame;
  frame.source = name;
  frame.stamp = cloud.header.stamp();
  // A cloud without points (width or height 0) is an empty frame, 0 x 1, and its rows are not
  // walked: 0 x 2,000,000,000 passed every check above and walked 2e9 empty rows (fuzz_bag_messages).
  const bool organised = cloud.height > 1 && *points > 0;
  frame.width = organised ? cloud.width : static_cast<std::uint32_t>(*points);
  frame.height = organised ? cloud.height : 1;
  frame.points.reserve(*points);
  const bool swap = cloud.big_endian != (std::endian::native == std::endian::big);
  const std::uint32_t rows = *points > 0 ? cloud.height : 0;
  for (std::uint32_t r = 0; r < rows; ++r) {
    const std::uint8_t* row = cloud.data.data() + std::uint64_t{r} * cloud.row_step;
    for (std::uint32_t c = 0; c < cloud.width; ++c) {
      const std::uint8_t* p = row + std::uint64_t{c} * cloud.point_step;
      Eigen::Vector3f v(read_coordinate(p, x, swap), read_coordinate(p, y, swap), read_coordinate(p, z, swap));
      if (!v.allFinite()) v.setConstant(std::numeric_limits<float>::quiet_NaN());
      frame.points.push_back(v);
    }
  }
  return frame;
}

}  // namespace cbostm::bag
