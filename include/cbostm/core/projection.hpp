#pragma once
// Where an area of interest lands in an organised frame: with the frame's pinhole camera and
// W_T_S, only the pixels the area's box projects to can hold its points, so the counts
// (cbostm/core/occupancy.hpp) need visit only those (docs/method.md#pixel-windows).
#include <cbostm/core/area.hpp>
#include <cbostm/core/intrinsics_estimate.hpp>
#include <cbostm/core/pinhole.hpp>
#include <cbostm/core/pixel_window.hpp>

#include <Eigen/Geometry>

namespace cbostm {

// The image rectangle that holds the projection of the area's box, grown by one pixel on every
// side and clamped to K's width x height: the rectangle of its 8 corners for a box wholly in front
// of the camera. A box projects inside the hull of its corners, so the window holds every pixel
// whose point falls in the area (by the test count_area_occupancy uses) when the frame is K's
// image. A box that reaches past the camera plane is cut 1 mm in front of it first (no depth camera
// returns a point nearer) and the cut box projected: its cut face lands far out, so the window
// runs to the image's edge on that side, or is empty when the cut box lies wholly beside the view.
// Empty when the box lies entirely behind the camera or outside the image; the whole image when
// the pose is not finite.
[[nodiscard]] PixelWindow project_area(const AreaBox& area, const Eigen::Isometry3d& W_T_S, const PinholeIntrinsics& K);

// The window of the area grown by half a cell of `grid` on every side, which the half-cell counts
// of the shift search read (count_half_cell_occupancy with a window): project_area of
// grown_by_half_a_cell(area, grid).
[[nodiscard]] PixelWindow project_half_cell_area(const AreaBox& area, const GridShape& grid,
                                                 const Eigen::Isometry3d& W_T_S, const PinholeIntrinsics& K);

}  // namespace cbostm
