#include "voxel_thin.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

namespace cbostm::pose_detail {
namespace {

// A voxel's integer coordinates, 21 bits each (offset so that negatives fit): +-10 km at 1 cm.
std::uint64_t pack(const Eigen::Vector3i& k) {
  constexpr std::int64_t kOffset = 1 << 20;
  constexpr std::uint64_t kMask = (1u << 21) - 1;
  return ((static_cast<std::uint64_t>(k.x() + kOffset) & kMask) << 42) |
         ((static_cast<std::uint64_t>(k.y() + kOffset) & kMask) << 21) |
         (static_cast<std::uint64_t>(k.z() + kOffset) & kMask);
}

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::vector<Eigen::Vector3d> voxel_thin(const std::vector<Eigen::Vector3f>& points, double voxel) {
  // An open-addressing table of voxel -> slot: a crop of 200k points has some 50k voxels, and a
  // node per voxel (std::unordered_map) spent more time in malloc than in the thinning.
  const std::size_t capacity = std::bit_ceil(2 * points.size() + 16);
  constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::vector<std::uint64_t> keys(capacity, kEmpty);
  std::vector<std::uint32_t> slots(capacity);
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  const double inv = 1.0 / voxel;
  for (const Eigen::Vector3f& pf : points) {
    if (!pf.allFinite()) continue;
    const Eigen::Vector3d p = pf.cast<double>();
    const std::uint64_t key = pack(Eigen::Vector3i((p * inv).array().floor().cast<int>()));
    std::size_t i = mix(key) & (capacity - 1);
    while (keys[i] != kEmpty && keys[i] != key) i = (i + 1) & (capacity - 1);
    if (keys[i] == kEmpty) {
      keys[i] = key;
      slots[i] = static_cast<std::uint32_t>(sum.size());
      sum.push_back(p);
      count.push_back(1);
    } else {
      sum[slots[i]] += p;
      ++count[slots[i]];
    }
  }
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] /= count[i];
  return sum;
}

}  // namespace cbostm::pose_detail
