// Which quarter- and half-turns about O map a model cloud onto itself (include/cbostm/pose/model_symmetries.hpp).
// A model read from a file carries no symmetries; without them a box fitted the other way round
// (equally right) would count as 180 deg off.
#include <cbostm/pose/model_symmetries.hpp>

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace cbostm {
namespace {

// Points hashed into cubic cells of the tolerance, for "is there a point within tolerance".
class CellGrid {
 public:
  CellGrid(const std::vector<Eigen::Vector3f>& points, double cell) : points_(points), cell_(cell) {
    for (std::size_t i = 0; i < points.size(); ++i) cells_[key(index(points[i]))].push_back(i);
  }

  [[nodiscard]] bool near(const Eigen::Vector3f& p) const {
    const Eigen::Vector3i c = index(p);
    const auto tol2 = static_cast<float>(cell_ * cell_);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (std::size_t i : it->second)
            if ((points_[i] - p).squaredNorm() <= tol2) return true;
        }
    return false;
  }

 private:
  [[nodiscard]] Eigen::Vector3i index(const Eigen::Vector3f& p) const {
    return (p.cast<double>() / cell_).array().floor().cast<int>();
  }
  [[nodiscard]] static std::uint64_t key(const Eigen::Vector3i& c) {
    // 21 bits per axis: cells of a few mm cover +-5 km, far beyond any model.
    auto u = [](int v) { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v) & 0x1FFFFFU); };
    return u(c.x()) | (u(c.y()) << 21) | (u(c.z()) << 42);
  }

  const std::vector<Eigen::Vector3f>& points_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

// The 24 rotations that map the axes onto +-axes (signed permutation matrices of determinant +1).
std::vector<Eigen::Matrix3d> axis_rotations() {
  std::vector<Eigen::Matrix3d> out;
  const std::array<std::array<int, 3>, 6> perms{{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (const auto& perm : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
      for (int row = 0; row < 3; ++row) R(row, perm[static_cast<std::size_t>(row)]) = (signs >> row & 1) ? -1.0 : 1.0;
      if (R.determinant() > 0.0) out.push_back(R);
    }
  return out;
}

}  // namespace

std::vector<Eigen::Isometry3d> model_symmetries(const std::vector<Eigen::Vector3f>& points, double tolerance,
                                                double share) {
  if (!(tolerance > 0.0)) throw Error(fmt::format("model_symmetries: tolerance {} must be > 0", tolerance));
  if (!(share > 0.0 && share <= 1.0)) throw Error(fmt::format("model_symmetries: share {} is not in (0, 1]", share));
  std::vector<Eigen::Isometry3d> out;
  if (points.size() < 10) return out;
  const CellGrid grid(points, tolerance);
  const auto allowed_misses = static_cast<std::size_t>(std::floor((1.0 - share) * static_cast<double>(points.size())));
  for (const Eigen::Matrix3d& R : axis_rotations()) {
    if (R.isIdentity()) continue;
    const Eigen::Matrix3f Rf = R.cast<float>();
    std::size_t misses = 0;
    for (const Eigen::Vector3f& p : points)
      if (!grid.near(Rf * p) && ++misses > allowed_misses) break;
    if (misses > allowed_misses) continue;
    Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
    S.linear() = R;
    out.push_back(S);
  }
  return out;
}

}  // namespace cbostm
