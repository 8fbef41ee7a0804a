// What PointNet sees of a frame: the crop in the area box's frame, and a fixed number of its points.
#include <cbostm/peers/pointnet.hpp>

#include <algorithm>
#include <numeric>

namespace cbostm::peers {

std::vector<Eigen::Vector3f> normalise_to_area(const std::vector<Eigen::Vector3f>& points_W, const AreaBox& area) {
  // p_unit = diag(2 / size) * A_T_W * p_W, so the box spans [-1, 1] on every axis.
  const Eigen::Isometry3d A_T_W = area.W_T_A().inverse();
  const Eigen::Matrix3f R = (Eigen::Vector3d(2.0 / area.size.x(), 2.0 / area.size.y(), 2.0 / area.size.z()).asDiagonal() *
                             A_T_W.linear()).cast<float>();
  const Eigen::Vector3f t = (Eigen::Vector3d(2.0 / area.size.x(), 2.0 / area.size.y(), 2.0 / area.size.z()).asDiagonal() *
                             A_T_W.translation()).cast<float>();
  std::vector<Eigen::Vector3f> out;
  out.reserve(points_W.size());
  for (const auto& p : points_W)
    if (p.allFinite()) out.emplace_back(R * p + t);
  return out;
}

std::vector<Eigen::Vector3f> sample_points(const std::vector<Eigen::Vector3f>& points, std::size_t n,
                                           std::mt19937_64& rng) {
  if (points.empty()) return std::vector<Eigen::Vector3f>(n, Eigen::Vector3f::Zero());
  std::vector<std::size_t> idx(points.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::vector<Eigen::Vector3f> out;
  out.reserve(n);
  if (points.size() >= n) {
    // Partial Fisher-Yates: the first n of a random permutation.
    for (std::size_t i = 0; i < n; ++i) {
      std::uniform_int_distribution<std::size_t> pick(i, idx.size() - 1);
      std::swap(idx[i], idx[pick(rng)]);
      out.push_back(points[idx[i]]);
    }
    return out;
  }
  out = points;
  std::uniform_int_distribution<std::size_t> any(0, points.size() - 1);
  while (out.size() < n) out.push_back(points[any(rng)]);
  return out;
}

}  // namespace cbostm::peers
