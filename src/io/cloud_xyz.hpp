#pragma once
// Takes x, y and z (or a normal's three components) out of packed point data by offset, stride
// and type, whatever other fields sit around them, so one loop serves every PCD and PLY layout
// (interleaved or planar).
#include <cbostm/core/frame.hpp>

#include <array>
#include <cstdint>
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

}  // namespace cbostm::io
