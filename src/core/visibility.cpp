// What the sensor saw of an area: each half cell's centre projected into the organised frame and
// compared with the depth its pixel returned.
#include <cbostm/core/visibility.hpp>

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cbostm {

const char* to_string(Sight s) {
  switch (s) {
    case Sight::out_of_view: return "out_of_view";
    case Sight::occluded: return "occluded";
    case Sight::no_return: return "no_return";
    case Sight::visible: return "visible";
  }
  return "?";
}

void CellSight::set(std::size_t i, Sight s) {
  visible.set(i, s == Sight::visible);
  occluded.set(i, s == Sight::occluded);
  no_return.set(i, s == Sight::no_return);
}

HalfCellSight look_at_half_cells(const FrameView& frame, const PinholeIntrinsics& K, const Eigen::Isometry3d& W_T_S,
                                 const AreaBox& area, const GridShape& grid, const VisibilityOptions& options) {
  if (!frame.organised() || K.width != frame.width() || K.height != frame.height())
    throw Error(fmt::format("{}: visibility needs an organised frame of the camera's size: the frame is {}x{}, the "
                            "intrinsics {}x{}",
                            frame.source.empty() ? std::string_view("frame") : frame.source, frame.width(),
                            frame.height(), K.width, K.height));
  if (!(K.fx > 0.0) || !(K.fy > 0.0))
    throw Error(fmt::format("{}: intrinsics fx {} fy {}: must be positive",
                            frame.source.empty() ? std::string_view("frame") : frame.source, K.fx, K.fy));
  HalfCellSight out;
  out.grid = grid;
  out.fine = {2 * grid.nx + 2, 2 * grid.ny + 2, 2 * grid.nz + 2};
  const std::size_t n = out.fine.cells();
  out.sight.assign(n, Sight::out_of_view);
  out.return_depth.assign(n, std::numeric_limits<float>::quiet_NaN());
  out.sample_depth.assign(n, std::numeric_limits<float>::quiet_NaN());
  out.blocked_from_outside.assign(n, false);

  // Half cell h along an axis spans [h - 1, h) half cells from the area's corner: its centre is at
  // (h - 0.5) half cells.
  const Eigen::Isometry3d S_T_A = W_T_S.inverse() * area.W_T_A();
  const Eigen::Vector3d half_cell(area.size.x() / (2.0 * grid.nx), area.size.y() / (2.0 * grid.ny),
                                  area.size.z() / (2.0 * grid.nz));
  const Eigen::Vector3d first = S_T_A * (-0.5 * area.size + 0.5 * half_cell);
  const Eigen::Vector3d step_x = S_T_A.linear().col(0) * half_cell.x();
  const Eigen::Vector3d step_y = S_T_A.linear().col(1) * half_cell.y();
  const Eigen::Vector3d step_z = S_T_A.linear().col(2) * half_cell.z();
  // Whether a return lies in the area grown by half a cell (the half cells' extent), in A's frame.
  const Eigen::Isometry3d A_T_S = S_T_A.inverse();
  const Eigen::Vector3d reach = 0.5 * area.size + half_cell;
  const auto inside_area = [&](const Eigen::Vector3f& p_S) {
    return ((A_T_S * p_S.cast<double>()).cwiseAbs().array() <= reach.array()).all();
  };
  const auto W = static_cast<long>(K.width);
  const auto H = static_cast<long>(K.height);
  constexpr double kNearPlane = 1e-3;  // [m] a sample this close to the camera plane projects nowhere sensible

  for (int z = 0; z < out.fine.nz; ++z)
    for (int y = 0; y < out.fine.ny; ++y)
      for (int x = 0; x < out.fine.nx; ++x) {
        const Eigen::Vector3d p = first + step_x * x + step_y * y + step_z * z;
        const std::size_t i = out.fine.index(x, y, z);
        out.sample_depth[i] = static_cast<float>(p.z());
        if (p.z() < kNearPlane) continue;
        const double u = K.fx * p.x() / p.z() + K.cx;
        const double v = K.fy * p.y() / p.z() + K.cy;
        if (!(u > -0.5 && u < static_cast<double>(W) - 0.5 && v > -0.5 && v < static_cast<double>(H) - 0.5)) continue;
        const long ui = std::lround(u);
        const long vi = std::lround(v);
        const Eigen::Vector3f q = frame.point(static_cast<std::size_t>(vi * W + ui));
        const float d = q.z();
        if (!std::isfinite(d) || d <= 0.0F) {
          out.sight[i] = Sight::no_return;
          continue;
        }
        out.return_depth[i] = d;
        out.sight[i] = d >= p.z() - options.tolerance(p.z()) ? Sight::visible : Sight::occluded;
        if (out.sight[i] == Sight::occluded) out.blocked_from_outside[i] = !inside_area(q);
      }
  return out;
}

CellSight cell_sight(const HalfCellSight& half, const Eigen::Vector3i& shift) {
  if ((shift.array().abs() > 1).any())
    throw Error(fmt::format("cell_sight: shift ({}, {}, {}) half cells: each must be -1, 0 or 1", shift.x(), shift.y(),
                            shift.z()));
  const GridShape& g = half.grid;
  const GridShape& f = half.fine;
  CellSight out{Signature(g.cells()), Signature(g.cells()), Signature(g.cells()), Signature(g.cells())};
  if (half.sight.size() != f.cells()) return out;
  const bool blockers = half.blocked_from_outside.size() == f.cells();
  // Coarse cell c at shift s gathers half cells 2c + s + 1 and 2c + s + 2 along each axis, as
  // shifted_occupancy does.
  const Eigen::Vector3i first = shift + Eigen::Vector3i::Ones();
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        std::array<int, 4> votes{};
        int from_outside = 0;
        for (int dz = 0; dz < 2; ++dz)
          for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
              const std::size_t h = f.index(2 * x + first.x() + dx, 2 * y + first.y() + dy, 2 * z + first.z() + dz);
              ++votes[static_cast<std::size_t>(half.sight[h])];
              from_outside += blockers && half.blocked_from_outside[h];
            }
        const auto count = [&](Sight s) { return votes[static_cast<std::size_t>(s)]; };
        Sight s = Sight::out_of_view;
        if (count(Sight::visible) >= 4) s = Sight::visible;
        else if (count(Sight::occluded) > 0 && count(Sight::occluded) >= count(Sight::no_return) &&
                 count(Sight::occluded) >= count(Sight::out_of_view))
          s = Sight::occluded;
        else if (count(Sight::no_return) > 0 && count(Sight::no_return) >= count(Sight::out_of_view))
          s = Sight::no_return;
        else if (count(Sight::visible) > count(Sight::out_of_view)) s = Sight::visible;
        out.set(g.index(x, y, z), s);
        if (s == Sight::occluded && 2 * from_outside >= count(Sight::occluded))
          out.blocked_from_outside.set(g.index(x, y, z));
      }
  return out;
}

Blocker blocker_in_front(const HalfCellSight& half, const Signature& cells) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const GridShape& g = half.grid;
  const GridShape& f = half.fine;
  std::vector<float> depths, gaps;
  if (cells.size() != g.cells() || half.sight.size() != f.cells()) return {kNaN, kNaN};
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        if (!cells.test(g.index(x, y, z))) continue;
        for (int dz = 1; dz <= 2; ++dz)
          for (int dy = 1; dy <= 2; ++dy)
            for (int dx = 1; dx <= 2; ++dx) {
              const std::size_t i = f.index(2 * x + dx, 2 * y + dy, 2 * z + dz);
              if (half.sight[i] != Sight::occluded) continue;
              if (half.blocked_from_outside.size() == half.sight.size() && !half.blocked_from_outside[i]) continue;
              depths.push_back(half.return_depth[i]);
              gaps.push_back(half.sample_depth[i] - half.return_depth[i]);
            }
      }
  const auto median = [&](std::vector<float>& v) {
    if (v.empty()) return kNaN;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return static_cast<double>(*mid);
  };
  return {median(depths), median(gaps)};
}

}  // namespace cbostm
