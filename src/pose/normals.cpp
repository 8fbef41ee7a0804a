#include "normals.hpp"

#include <Eigen/Eigenvalues>
#include <cstdint>
#include <unordered_map>

namespace cbostm::pose_detail {
namespace {

struct KeyHash {
  std::size_t operator()(const Eigen::Vector3i& k) const {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(k.x()) * 73856093u) ^
                                    (static_cast<std::uint64_t>(k.y()) * 19349669u) ^
                                    (static_cast<std::uint64_t>(k.z()) * 83492791u));
  }
};

}  // namespace

std::vector<Eigen::Vector3d> estimate_normals(const std::vector<Eigen::Vector3d>& points, double radius) {
  const double inv = 1.0 / radius;
  std::unordered_map<Eigen::Vector3i, std::vector<std::size_t>, KeyHash> cells;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) {
    cells[Eigen::Vector3i((points[i] * inv).array().floor().cast<int>())].push_back(i);
    mean += points[i];
  }
  if (!points.empty()) mean /= static_cast<double>(points.size());

  std::vector<Eigen::Vector3d> normals(points.size());
  const double r2 = radius * radius;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    const Eigen::Vector3i key((p * inv).array().floor().cast<int>());
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int n = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells.find(key + Eigen::Vector3i(dx, dy, dz));
          if (it == cells.end()) continue;
          for (std::size_t j : it->second) {
            const Eigen::Vector3d d = points[j] - p;
            if (d.squaredNorm() > r2) continue;
            sum += d;
            outer += d * d.transpose();
            ++n;
          }
        }
    Eigen::Vector3d normal = p - mean;
    if (n >= 3) {
      const Eigen::Vector3d m = sum / n;
      const Eigen::Matrix3d cov = outer / n - m * m.transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      normal = eig.eigenvectors().col(0);
    }
    normals[i] = normal.norm() > 0.0 ? normal.normalized() : Eigen::Vector3d::UnitZ();
  }
  return normals;
}

}  // namespace cbostm::pose_detail
