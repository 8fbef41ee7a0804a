#include <cbostm/occupancy.hpp>

namespace cbostm {
namespace {

// Everything the inner loop needs, in float: A_T_S moves a sensor point into the box frame with
// its origin at the box's minimum corner, scaled to cell units.
struct CellMapping {
  Eigen::Matrix3f R;
  Eigen::Vector3f t;
  float nx, ny, nz;

  CellMapping(const Eigen::Isometry3d& W_T_S, const AreaBox& area, const GridShape& grid) {
    const Eigen::Isometry3d A_T_S = area.W_T_A().inverse() * W_T_S;
    const Eigen::Vector3d cells(grid.nx, grid.ny, grid.nz);
    const Eigen::Vector3d scale = cells.cwiseQuotient(area.size);
    R = (scale.asDiagonal() * A_T_S.linear()).cast<float>();
    t = (scale.asDiagonal() * (A_T_S.translation() + area.size / 2.0)).cast<float>();
    nx = static_cast<float>(grid.nx);
    ny = static_cast<float>(grid.ny);
    nz = static_cast<float>(grid.nz);
  }
  // NaN fails every comparison, so non-finite points drop out without a separate test.
  [[nodiscard]] bool inside(const Eigen::Vector3f& u) const {
    return u.x() >= 0.0F && u.x() < nx && u.y() >= 0.0F && u.y() < ny && u.z() >= 0.0F && u.z() < nz;
  }
};

}  // namespace

AreaOccupancy count_area_occupancy(const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& W_T_S,
                                   const AreaBox& area, const GridShape& grid) {
  const CellMapping map(W_T_S, area, grid);
  AreaOccupancy out;
  out.counts.assign(grid.cells(), 0);
  const auto nx = static_cast<std::size_t>(grid.nx);
  const auto nxy = nx * static_cast<std::size_t>(grid.ny);
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector3f u = map.R * p + map.t;
    if (!map.inside(u)) continue;
    const auto ix = static_cast<std::size_t>(u.x());
    const auto iy = static_cast<std::size_t>(u.y());
    const auto iz = static_cast<std::size_t>(u.z());
    ++out.counts[ix + nx * iy + nxy * iz];
    ++out.points_in_area;
  }
  return out;
}

Signature signature_from_counts(const std::vector<std::uint32_t>& counts, std::uint32_t min_points) {
  Signature s(counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i)
    if (counts[i] >= min_points) s.set(i);
  return s;
}

std::vector<Eigen::Vector3f> crop_to_area(const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& W_T_S,
                                          const AreaBox& area) {
  const GridShape unit{1, 1, 1};
  const CellMapping map(W_T_S, area, unit);
  const Eigen::Matrix3f W_R_S = W_T_S.linear().cast<float>();
  const Eigen::Vector3f W_t_S = W_T_S.translation().cast<float>();
  std::vector<Eigen::Vector3f> out;
  for (const Eigen::Vector3f& p : points)
    if (map.inside(map.R * p + map.t)) out.emplace_back(W_R_S * p + W_t_S);
  return out;
}

}  // namespace cbostm
