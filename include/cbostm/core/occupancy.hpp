#pragma once
// Register, crop and voxelise in one pass over a frame: the per-frame hot path.
#include <cbostm/core/area.hpp>
#include <cbostm/core/frame_view.hpp>
#include <cbostm/core/pixel_window.hpp>
#include <cbostm/core/signature.hpp>

#include <cstdint>
#include <vector>

namespace cbostm {

struct AreaOccupancy {
  std::vector<std::uint32_t> counts;  // points per cell, cell index x + nx*(y + ny*z)
  std::size_t points_in_area = 0;
};

// Counts the points of `points` (sensor frame) that fall into `area` once moved to the world by
// W_T_S. NaN and Inf points never land in a cell. Reads every point once and copies nothing; on
// CPUs with AVX2 it takes eight points per step (occupancy_kernel() says which loop runs): packed
// floats by plain loads, any other layout of the view (a PointCloud2's, PCL's) by gathers.
[[nodiscard]] AreaOccupancy count_area_occupancy(const FrameView& points,
                                                 const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                                 const GridShape& grid);

// The same count over only the pixels of `window` (columns u0..u1, rows v0..v1 of an organised
// view, clamped to it; an unorganised view is read whole, its window ignored). With the window
// project_area gives for this area, W_T_S and the frame's own camera, the counts equal the full
// pass exactly: the points outside it cannot fall in the area (docs/method.md#pixel-windows).
[[nodiscard]] AreaOccupancy count_area_occupancy(const FrameView& points, const Eigen::Isometry3d& W_T_S,
                                                 const AreaBox& area, const GridShape& grid,
                                                 const PixelWindow& window);

// The same count done by the portable one-point-at-a-time loop. count_area_occupancy gives exactly
// these counts (same cells, same points_in_area) whichever loop it runs; kept public as the
// reference that tests and benchmarks compare it with.
[[nodiscard]] AreaOccupancy count_area_occupancy_scalar(const FrameView& points,
                                                        const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                                        const GridShape& grid);
[[nodiscard]] AreaOccupancy count_area_occupancy_scalar(const FrameView& points,
                                                        const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                                        const GridShape& grid, const PixelWindow& window);

// The loop count_area_occupancy runs on this CPU, chosen once at run time: "avx2" (8 points per
// step, on CPUs with AVX2) or "scalar".
[[nodiscard]] const char* occupancy_kernel();

// The counts of an area on a grid twice as fine, over the area grown by half a cell on every side,
// so that the area's own grid can be read off it moved by half a cell along its axes (the shift
// search, docs/method.md#shift-search).
struct HalfCellOccupancy {
  GridShape grid;                     // the area's grid
  GridShape fine;                     // 2nx+2 x 2ny+2 x 2nz+2 half cells; half cell 1 starts at the area's corner
  std::vector<std::uint32_t> counts;  // points per half cell, index fine.index(x, y, z)
};

// One pass, by the same loop as count_area_occupancy (AVX2 where the CPU has it). A point's
// half-cell coordinate is exactly twice its cell coordinate, so shifted_occupancy(.., zero) gives
// exactly count_area_occupancy's counts.
[[nodiscard]] HalfCellOccupancy count_half_cell_occupancy(const FrameView& points,
                                                          const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                                          const GridShape& grid);
// The same over only the pixels of `window`, as count_area_occupancy with a window. The half cells
// reach half a cell past the area, so the window that gives exactly the full pass is
// project_half_cell_area's (cbostm/core/projection.hpp), not the area's own.
[[nodiscard]] HalfCellOccupancy count_half_cell_occupancy(const FrameView& points,
                                                          const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                                          const GridShape& grid, const PixelWindow& window);
// The same by the portable loop, the reference for tests.
[[nodiscard]] HalfCellOccupancy count_half_cell_occupancy_scalar(const FrameView& points,
                                                                 const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                                                 const GridShape& grid);
[[nodiscard]] HalfCellOccupancy count_half_cell_occupancy_scalar(const FrameView& points,
                                                                 const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                                                 const GridShape& grid, const PixelWindow& window);

// The counts of the area's grid moved by `shift` half cells along the area's x, y, z (each -1, 0
// or 1; anything else throws cbostm::Error): each cell sums a block of 2x2x2 half cells.
[[nodiscard]] AreaOccupancy shifted_occupancy(const HalfCellOccupancy& half, const Eigen::Vector3i& shift);

// Bit i is set where counts[i] >= min_points (min_points >= 1).
[[nodiscard]] Signature signature_from_counts(const std::vector<std::uint32_t>& counts, std::uint32_t min_points);

// The area's signature read at one shift (ShiftedSignature::shift in half cells along its axes).
struct ShiftedSignature {
  Eigen::Vector3i shift = Eigen::Vector3i::Zero();
  Signature signature;
  // The cells the frame could tell about at this shift (visibility.hpp, known_cells); empty: all.
  Signature known;
};

// The shift search's placements: x and y each at -1, 0 and +1 half cell (9), zero first. Shifts
// along z too (27) measured no better (docs/method.md#shift-search).
[[nodiscard]] const std::vector<Eigen::Vector3i>& search_shifts();

// The signatures of `half` at every shift of search_shifts(), bits set from min_points.
[[nodiscard]] std::vector<ShiftedSignature> shifted_signatures(const HalfCellOccupancy& half, std::uint32_t min_points);

// The points inside the area, in the world frame (for pose estimation and previews).
[[nodiscard]] std::vector<Eigen::Vector3f> crop_to_area(const FrameView& points,
                                                        const Eigen::Isometry3d& W_T_S, const AreaBox& area);

}  // namespace cbostm
