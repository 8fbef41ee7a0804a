#pragma once
// Takes x, y and z (or a normal's three components) out of packed point data by offset, stride
// and type, whatever other fields sit around them, so one loop serves every PCD and PLY layout
// (interleaved or planar).
#include <cbostm/core/frame.hpp>

#include <pcl/PCLPointCloud2.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cbostm::io {

// One coordinate: where the first point's value is, how far apart consecutive points' values
// are, and whether it is float64 (else float32).
struct CoordColumn {
  const std::uint8_t* first = nullptr;
  std::size_t stride = 0;
  bool is_double = false;
};

// Writes n points (or normals); one with any non-finite component (or a double too large for
// float) becomes NaN in all three, so organised frames keep their shape.
void fill_xyz(const std::array<CoordColumn, 3>& xyz, std::size_t n, std::vector<Eigen::Vector3f>& out);

// Fills frame.points/width/height from a PCL blob, and frame.normals when it has all of
// normal_x/y/z. Throws cbostm::Error naming `name` when the blob has no float x/y/z, has
// non-float normals, or is smaller than its shape says.
void xyz_from_cloud(const pcl::PCLPointCloud2& cloud, Frame& frame, const std::string& name);

}  // namespace cbostm::io
