#include <cbostm/core/projection.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cbostm {
namespace {

// Corners this close to the camera plane (or past it) project without bound.
constexpr double kNearPlane = 1e-3;  // [m]
// Grown by one pixel on every side, for the float rounding of points and of the counts' mapping
// and the fit of estimated intrinsics (within 0.5 px, intrinsics_estimate.hpp).
constexpr double kMarginPx = 1.0;

// Pixels [lo, hi) of [0, n): pixel k has its centre at k, so a projection in [first, last] touches
// pixels floor(first) .. floor(last) + 1, grown by the margin. Empty when it misses the image.
bool clamp_span(double first, double last, std::uint32_t n, std::uint32_t& lo, std::uint32_t& hi) {
  const double a = std::floor(first) - kMarginPx;
  const double b = std::floor(last) + 1.0 + kMarginPx;
  if (b <= 0.0 || a >= static_cast<double>(n)) return false;
  lo = static_cast<std::uint32_t>(std::max(a, 0.0));
  hi = static_cast<std::uint32_t>(std::min(b, static_cast<double>(n)));
  return lo < hi;
}

}  // namespace

PixelWindow project_area(const AreaBox& area, const Eigen::Isometry3d& W_T_S, const PinholeIntrinsics& K) {
  const PixelWindow whole = PixelWindow::whole(K.width, K.height);
  if (whole.empty()) return whole;
  const Eigen::Isometry3d S_T_A = W_T_S.inverse() * area.W_T_A();
  const Eigen::Vector3d half = area.size / 2.0;
  double u_min = std::numeric_limits<double>::infinity(), v_min = u_min;
  double u_max = -u_min, v_max = -u_min;
  bool all_behind = true, reaches_plane = false;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(),
                                 (k & 4) ? half.z() : -half.z());
    const Eigen::Vector3d p = S_T_A * corner;
    if (!p.allFinite()) return whole;
    all_behind = all_behind && p.z() < -kNearPlane;
    if (p.z() <= kNearPlane) {
      reaches_plane = true;
      continue;
    }
    const double u = K.fx * p.x() / p.z() + K.cx;
    const double v = K.fy * p.y() / p.z() + K.cy;
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  }
  if (all_behind) return {};
  if (reaches_plane) return whole;
  if (!std::isfinite(u_min + u_max + v_min + v_max)) return whole;
  PixelWindow w;
  if (!clamp_span(u_min, u_max, K.width, w.u0, w.u1) || !clamp_span(v_min, v_max, K.height, w.v0, w.v1)) return {};
  return w;
}

PixelWindow project_half_cell_area(const AreaBox& area, const GridShape& grid, const Eigen::Isometry3d& W_T_S,
                                   const PinholeIntrinsics& K) {
  return project_area(grown_by_half_a_cell(area, grid), W_T_S, K);
}

}  // namespace cbostm
