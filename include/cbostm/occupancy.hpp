#pragma once
// Register, crop and voxelise in one pass over a frame: the per-frame hot path.
#include <cbostm/area.hpp>
#include <cbostm/frame.hpp>
#include <cbostm/signature.hpp>

#include <cstdint>
#include <vector>

namespace cbostm {

struct AreaOccupancy {
  std::vector<std::uint32_t> counts;  // points per cell, cell index x + nx*(y + ny*z)
  std::size_t points_in_area = 0;
};

// Counts the points of `points` (sensor frame) that fall into `area` once moved to the world by
// W_T_S. NaN and Inf points never land in a cell. Reads every point once and copies nothing; on
// CPUs with AVX2 it takes eight points per step (occupancy_kernel() says which loop runs).
[[nodiscard]] AreaOccupancy count_area_occupancy(const std::vector<Eigen::Vector3f>& points,
                                                 const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                                 const GridShape& grid);

// The same count done by the portable one-point-at-a-time loop. count_area_occupancy gives exactly
// these counts (same cells, same points_in_area) whichever loop it runs; kept public as the
// reference that tests and benchmarks compare it with.
[[nodiscard]] AreaOccupancy count_area_occupancy_scalar(const std::vector<Eigen::Vector3f>& points,
                                                        const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                                        const GridShape& grid);

// The loop count_area_occupancy runs on this CPU, chosen once at run time: "avx2" (8 points per
// step, on CPUs with AVX2) or "scalar".
[[nodiscard]] const char* occupancy_kernel();

// Bit i is set where counts[i] >= min_points (min_points >= 1).
[[nodiscard]] Signature signature_from_counts(const std::vector<std::uint32_t>& counts, std::uint32_t min_points);

// The points inside the area, in the world frame (for pose estimation and previews).
[[nodiscard]] std::vector<Eigen::Vector3f> crop_to_area(const std::vector<Eigen::Vector3f>& points,
                                                        const Eigen::Isometry3d& W_T_S, const AreaBox& area);

}  // namespace cbostm
