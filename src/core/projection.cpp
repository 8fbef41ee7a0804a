#include <cbostm/core/projection.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cbostm {
namespace {

// No depth camera returns a point this close to its camera plane (a Kinect's nearest is 0.4 m), so
// the part of a box nearer than this, or behind the camera, holds no point of the frame. Clipping
// it off keeps the window bounded for a box that reaches past the camera plane beside the view.
constexpr double kNearPlane = 1e-3;  // [m]
// Grown by one pixel on every side, for the float rounding of points and of the counts' mapping
// and the fit of estimated intrinsics (within 0.5 px, intrinsics_estimate.hpp).
constexpr double kMarginPx = 1.0;

// Pixels [lo, hi) of [0, n): pixel k has its centre at k, so a projection in [first, last] touches
// pixels floor(first) .. floor(last) + 1, grown by the margin. False when it misses the image.
bool clamp_span(double first, double last, std::uint32_t n, std::uint32_t& lo, std::uint32_t& hi) {
  const double a = std::floor(first) - kMarginPx;
  const double b = std::floor(last) + 1.0 + kMarginPx;
  if (!(b > 0.0) || !(a < static_cast<double>(n))) return false;
  lo = static_cast<std::uint32_t>(std::max(a, 0.0));
  hi = static_cast<std::uint32_t>(std::min(b, static_cast<double>(n)));
  return lo < hi;
}

// The image rectangle spanned by points in the sensor frame (each at z >= kNearPlane).
struct Span {
  double u_min = std::numeric_limits<double>::infinity(), v_min = u_min;
  double u_max = -u_min, v_max = -u_min;
  bool any = false;
  void add(const Eigen::Vector3d& p, const PinholeIntrinsics& K) {
    const double u = K.fx * p.x() / p.z() + K.cx;
    const double v = K.fy * p.y() / p.z() + K.cy;
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
    any = true;
  }
};

}  // namespace

PixelWindow project_area(const AreaBox& area, const Eigen::Isometry3d& W_T_S, const PinholeIntrinsics& K) {
  const PixelWindow whole = PixelWindow::whole(K.width, K.height);
  if (whole.empty()) return whole;
  const Eigen::Isometry3d S_T_A = W_T_S.inverse() * area.W_T_A();
  const Eigen::Vector3d half = area.size / 2.0;
  std::array<Eigen::Vector3d, 8> corner;
  for (int k = 0; k < 8; ++k) {
    corner[k] = S_T_A * Eigen::Vector3d((k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(),
                                        (k & 4) ? half.z() : -half.z());
    if (!corner[k].allFinite()) return whole;
  }
  // The box cut at the near plane is convex and lies in front of the camera, so its projection
  // lies in the hull of its vertices': the corners in front, and where edges cross the plane.
  Span span;
  for (int k = 0; k < 8; ++k) {
    if (corner[k].z() >= kNearPlane) span.add(corner[k], K);
    for (int axis = 1; axis < 8; axis <<= 1) {  // the edge to corner k + axis, once
      if ((k & axis) != 0) continue;
      const Eigen::Vector3d& a = corner[k];
      const Eigen::Vector3d& b = corner[k | axis];
      if ((a.z() < kNearPlane) == (b.z() < kNearPlane)) continue;
      const double s = (kNearPlane - a.z()) / (b.z() - a.z());
      Eigen::Vector3d cut = a + s * (b - a);
      cut.z() = kNearPlane;
      span.add(cut, K);
    }
  }
  if (!span.any) return {};  // wholly nearer than the near plane or behind the camera
  if (!std::isfinite(span.u_min + span.u_max + span.v_min + span.v_max)) return whole;
  PixelWindow w;
  if (!clamp_span(span.u_min, span.u_max, K.width, w.u0, w.u1) || !clamp_span(span.v_min, span.v_max, K.height, w.v0, w.v1))
    return {};
  return w;
}

PixelWindow project_half_cell_area(const AreaBox& area, const GridShape& grid, const Eigen::Isometry3d& W_T_S,
                                   const PinholeIntrinsics& K) {
  return project_area(grown_by_half_a_cell(area, grid), W_T_S, K);
}

}  // namespace cbostm
