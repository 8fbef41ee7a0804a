#include "voxel_thin.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace cbostm::pose_detail {
namespace {

struct VoxelKeyHash {
  std::size_t operator()(const Eigen::Vector3i& k) const {
    // The usual large-prime mix (Teschner et al. 2003).
    return static_cast<std::size_t>((static_cast<std::uint64_t>(k.x()) * 73856093u) ^
                                    (static_cast<std::uint64_t>(k.y()) * 19349669u) ^
                                    (static_cast<std::uint64_t>(k.z()) * 83492791u));
  }
};

}  // namespace

std::vector<Eigen::Vector3d> voxel_thin(const std::vector<Eigen::Vector3f>& points, double voxel) {
  std::unordered_map<Eigen::Vector3i, std::size_t, VoxelKeyHash> slot;
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  slot.reserve(points.size() / 4 + 16);
  const double inv = 1.0 / voxel;
  for (const Eigen::Vector3f& pf : points) {
    if (!pf.allFinite()) continue;
    const Eigen::Vector3d p = pf.cast<double>();
    const Eigen::Vector3i key((p * inv).array().floor().cast<int>());
    const auto [it, inserted] = slot.try_emplace(key, sum.size());
    if (inserted) {
      sum.push_back(p);
      count.push_back(1);
    } else {
      sum[it->second] += p;
      ++count[it->second];
    }
  }
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] /= count[i];
  return sum;
}

}  // namespace cbostm::pose_detail
