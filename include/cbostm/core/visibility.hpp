#pragma once
// What the sensor saw of an area, cell by cell: occupied, free or unseen, and why unseen. Read off
// the rays of an organised frame: each sample point of the area is projected into the image and
// its depth compared with the depth the pixel measured (docs/method.md#visibility).
#include <cbostm/core/area.hpp>
#include <cbostm/core/frame_view.hpp>
#include <cbostm/core/pinhole.hpp>
#include <cbostm/core/signature.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace cbostm {

// How one sample point of an area was seen along the ray of the pixel it projects to.
enum class Sight : std::uint8_t {
  out_of_view = 0,  // behind the camera or outside the image: no ray reaches it
  occluded = 1,     // the pixel's return lies in front of it: something stands between
  no_return = 2,    // the pixel returned nothing (glass, black, beyond range, nearer than range)
  visible = 3,      // the return lies at or beyond it: the ray reached it
};
[[nodiscard]] const char* to_string(Sight s);

struct VisibilityOptions {
  // A return within tolerance(z) in front of a sample still counts as reaching it: the depth noise
  // of a structured-light sensor, sigma = k z^2 (Khoshelham & Elberink 2012), three times, plus a
  // fixed part for quantisation and calibration.
  double tolerance_fixed = 0.02;  // [m]
  double noise_k = 1.4e-3;        // [1/m], Orbbec Astra / Kinect v1
  [[nodiscard]] double tolerance(double z) const { return tolerance_fixed + 3.0 * noise_k * z * z; }
};

// The sight of every half cell of the area's grid grown by half a cell on every side (the grid of
// HalfCellOccupancy, so the shift search can read both at the same placements), sampled at the
// half cell's centre.
struct HalfCellSight {
  GridShape grid;                  // the area's grid
  GridShape fine;                  // 2nx+2 x 2ny+2 x 2nz+2 half cells, as HalfCellOccupancy::fine
  std::vector<Sight> sight;        // per half cell, index fine.index(x, y, z)
  std::vector<float> return_depth;  // [m] optical depth the pixel measured (NaN: none or out of view)
  std::vector<float> sample_depth;  // [m] optical depth of the half cell's centre
  // Occluded half cells whose blocker (the pixel's point) lies outside the area grown by half a
  // cell: something between the sensor and the area, not the area's own contents.
  std::vector<bool> blocked_from_outside;
};

// Looks at every half cell of `area` in `frame`, an organised frame whose pixels follow `K`
// (K.width x K.height must be the frame's size; throws cbostm::Error otherwise). Visits one pixel
// per half cell, never the whole frame.
[[nodiscard]] HalfCellSight look_at_half_cells(const FrameView& frame, const PinholeIntrinsics& K,
                                               const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                               const GridShape& grid, const VisibilityOptions& options = {});

// The sight of each cell of the area's grid at one placement of the shift search (`shift` in half
// cells, each -1, 0 or 1), from its 2x2x2 half cells: visible where at least half of them are,
// otherwise the commonest reason (occluded before no return before out of view). A cell holding
// points is occupied whatever its sight; that is the signature's business, not this one's.
struct CellSight {
  Signature visible;    // the ray reached the cell: free, or occupied
  Signature occluded;   // something in front hid it
  Signature no_return;  // the pixels returned nothing
  // out of view: none of the three
  // Of the occluded cells, those most of whose occluded half cells were hidden by something outside
  // the area (HalfCellSight::blocked_from_outside). Read off a frame; not stored in templates.
  Signature blocked_from_outside;
  [[nodiscard]] std::size_t size() const { return visible.size(); }
  [[nodiscard]] Sight at(std::size_t i) const {
    if (visible.test(i)) return Sight::visible;
    if (occluded.test(i)) return Sight::occluded;
    if (no_return.test(i)) return Sight::no_return;
    return Sight::out_of_view;
  }
  void set(std::size_t i, Sight s);
  friend bool operator==(const CellSight& a, const CellSight& b) {
    return a.visible == b.visible && a.occluded == b.occluded && a.no_return == b.no_return;
  }
};
[[nodiscard]] CellSight cell_sight(const HalfCellSight& half, const Eigen::Vector3i& shift = Eigen::Vector3i::Zero());

// The three states of a cell: occupied (holds at least min_points points), free (seen through,
// empty), unseen (any reason).
enum class CellState : std::uint8_t { unseen = 0, free = 1, occupied = 2 };
[[nodiscard]] inline CellState cell_state(const Signature& occupied, const CellSight& sight, std::size_t i) {
  if (occupied.test(i)) return CellState::occupied;
  return sight.visible.test(i) ? CellState::free : CellState::unseen;
}

// What stands in front of the occluded half cells of `cells` (cells of the area's grid at zero
// shift, a mask of grid.cells() bits): the median optical depth of the returns that hid them, and
// the median of how far in front of them those returns lie [m]; both NaN without any.
struct Blocker {
  double depth;
  double gap;
};
[[nodiscard]] Blocker blocker_in_front(const HalfCellSight& half, const Signature& cells);

}  // namespace cbostm
