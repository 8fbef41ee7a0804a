#include "surface_lookup.hpp"

#include <cbostm/core/error.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace cbostm::pose_detail {

SurfaceLookup::SurfaceLookup(const std::vector<Eigen::Vector3d>& points, double cell, double margin) {
  if (points.empty() || !(cell > 0.0)) throw Error("pose reference: no points for the surface lookup");
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  origin_ = lo.array() - margin;
  inv_cell_ = 1.0 / cell;
  const Eigen::Vector3d extent = (hi - lo).array() + 2.0 * margin;
  nx_ = static_cast<long>(std::ceil(extent.x() * inv_cell_)) + 1;
  ny_ = static_cast<long>(std::ceil(extent.y() * inv_cell_)) + 1;
  nz_ = static_cast<long>(std::ceil(extent.z() * inv_cell_)) + 1;
  const double n = static_cast<double>(nx_) * ny_ * nz_;
  if (n > 5e7)
    throw Error("pose reference: " + std::to_string(static_cast<long long>(n)) +
                " lookup cells; the reference is too large for its cell size");
  index_.assign(static_cast<std::size_t>(n), -1);
  std::vector<float> dist2(index_.size(), std::numeric_limits<float>::infinity());

  auto centre = [&](long x, long y, long z) {
    return Eigen::Vector3d(origin_.x() + (x + 0.5) * cell, origin_.y() + (y + 0.5) * cell, origin_.z() + (z + 0.5) * cell);
  };
  auto at = [&](long x, long y, long z) { return static_cast<std::size_t>(x + nx_ * (y + ny_ * z)); };

  // Seeds: each reference point in its own cell.
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d g = (points[i] - origin_) * inv_cell_;
    const long x = static_cast<long>(g.x()), y = static_cast<long>(g.y()), z = static_cast<long>(g.z());
    const std::size_t c = at(x, y, z);
    const float d = static_cast<float>((points[i] - centre(x, y, z)).squaredNorm());
    if (d < dist2[c]) {
      dist2[c] = d;
      index_[c] = static_cast<std::int32_t>(i);
    }
  }
  // Propagation of the nearest seed, a forward and a backward raster sweep twice over (the
  // sequential Euclidean distance transform idea, Danielsson 1980): each cell takes a neighbour's
  // point when that point is nearer to its own centre.
  auto relax = [&](long x, long y, long z, int sign) {
    const std::size_t c = at(x, y, z);
    const Eigen::Vector3d m = centre(x, y, z);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          // Only the neighbours already visited in this sweep's direction.
          const int order = dz * 9 + dy * 3 + dx;
          if (order * sign >= 0) continue;
          const long X = x + dx, Y = y + dy, Z = z + dz;
          if (X < 0 || Y < 0 || Z < 0 || X >= nx_ || Y >= ny_ || Z >= nz_) continue;
          const std::int32_t k = index_[at(X, Y, Z)];
          if (k < 0) continue;
          const float d = static_cast<float>((points[static_cast<std::size_t>(k)] - m).squaredNorm());
          if (d < dist2[c]) {
            dist2[c] = d;
            index_[c] = k;
          }
        }
  };
  for (int round = 0; round < 2; ++round) {
    for (long z = 0; z < nz_; ++z)
      for (long y = 0; y < ny_; ++y)
        for (long x = 0; x < nx_; ++x) relax(x, y, z, +1);
    for (long z = nz_ - 1; z >= 0; --z)
      for (long y = ny_ - 1; y >= 0; --y)
        for (long x = nx_ - 1; x >= 0; --x) relax(x, y, z, -1);
  }
}

}  // namespace cbostm::pose_detail
