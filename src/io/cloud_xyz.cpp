#include "io/cloud_xyz.hpp"

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace cbostm::io {
namespace {

inline float load(const CoordColumn& c, std::size_t i) {
  const std::uint8_t* p = c.first + i * c.stride;
  if (c.is_double) {
    double d;
    std::memcpy(&d, p, sizeof d);
    return static_cast<float>(d);
  }
  float f;
  std::memcpy(&f, p, sizeof f);
  return f;
}

CoordColumn find_column(const pcl::PCLPointCloud2& cloud, const char* axis, const std::string& name) {
  for (const auto& f : cloud.fields) {
    if (f.name != axis) continue;
    if (f.datatype != pcl::PCLPointField::FLOAT32 && f.datatype != pcl::PCLPointField::FLOAT64) {
      throw Error(fmt::format("{}: field '{}' is not float32 or float64", name, axis));
    }
    const bool is_double = f.datatype == pcl::PCLPointField::FLOAT64;
    if (f.offset + (is_double ? 8u : 4u) > cloud.point_step) {
      throw Error(fmt::format("{}: field '{}' lies outside the point ({} bytes)", name, axis, cloud.point_step));
    }
    return {cloud.data.data() + f.offset, cloud.point_step, is_double};
  }
  throw Error(fmt::format("{}: no x/y/z fields (missing: {})", name, axis));
}

}  // namespace

void fill_xyz(const std::array<CoordColumn, 3>& c, std::size_t n, std::vector<Eigen::Vector3f>& out) {
  out.resize(n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    const float x = load(c[0], i), y = load(c[1], i), z = load(c[2], i);
    if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) {
      out[i] = Eigen::Vector3f(x, y, z);
    } else {
      out[i] = Eigen::Vector3f(nan, nan, nan);
    }
  }
}

void xyz_from_cloud(const pcl::PCLPointCloud2& cloud, Frame& frame, const std::string& name) {
  const std::array<CoordColumn, 3> c = {find_column(cloud, "x", name), find_column(cloud, "y", name),
                                        find_column(cloud, "z", name)};
  const std::size_t n = std::size_t{cloud.width} * cloud.height;
  // PCL lays its blobs out densely (row_step = width * point_step); check before walking it.
  if (n > 0 && (cloud.row_step != cloud.width * cloud.point_step || cloud.data.size() < n * cloud.point_step)) {
    throw Error(fmt::format("{}: data: {} bytes for {} points of {} bytes", name, cloud.data.size(), n,
                            cloud.point_step));
  }
  fill_xyz(c, n, frame.points);
  // Normals only as a complete set, as in the PCD header check. PCL's PLY reader has already
  // renamed a PLY file's nx/ny/nz to normal_x/y/z.
  const auto has = [&](const char* field) {
    return std::any_of(cloud.fields.begin(), cloud.fields.end(), [&](const auto& f) { return f.name == field; });
  };
  if (has("normal_x") && has("normal_y") && has("normal_z")) {
    fill_xyz({find_column(cloud, "normal_x", name), find_column(cloud, "normal_y", name),
              find_column(cloud, "normal_z", name)},
             n, frame.normals);
  }
  frame.width = cloud.width;
  frame.height = cloud.height;
}

}  // namespace cbostm::io
