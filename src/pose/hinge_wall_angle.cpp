#include "hinge_wall_angle.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace cbostm::pose_detail {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// [m] a point within it of a plane lies on it: 2.5 sigma of the depth noise and quantisation seen
// about the fitted planes at 3 m (1.5 cm, at 640x480 and 320x240 alike). A band of one sigma holds
// one step of the quantised depth rather than the surface, and tilts the line along it (docs/pose.md).
constexpr double kLineTolerance = 0.04;
constexpr std::size_t kMinPlanePoints = 60;
constexpr double kWallOffAxisDeg = 20.0;   // the wall runs along the closed leaf, give or take the localisation error
constexpr double kReachMargin = 0.05;      // [m] beyond the leaf's reach: wall
constexpr double kWallBand = 0.30;         // [m] wall points lie within this of the closed leaf's line
constexpr double kHingeToLeafLine = 0.15;  // [m] the leaf's line passes this near the hinge
constexpr int kRansacTries = 256;
constexpr std::size_t kScoredPoints = 2000;  // each RANSAC line is counted on this many at most
// Of the points in the leaf's region, the share its plane must hold: a seen leaf holds 50-100 %
// (pose_eval); a person or a box in front of it leaves a line through something else.
constexpr double kMinLeafShare = 0.35;
// The leaf's direction is refitted on its points farther than this share of its reach from the
// hinge. Seen from off-centre, the hinge-side jamb hides the leaf next to the hinge while it is
// opened less than about 15 deg, and the pixels along that edge mix the jamb's depth with the
// leaf's: fitted on them too, the leaf turned towards the wall by up to 0.9 deg (docs/pose.md).
// Refitting only under 15 deg measured no better.
constexpr double kNearHingeShare = 0.3;

// A point in the hinge's terms: along the closed leaf, towards its swing side, and along the axis.
struct Projected {
  Eigen::Vector2d uv;
  double h;
};

Projected project(const Eigen::Vector3d& x, const LeafGeometry& leaf, const Eigen::Vector3d& swing) {
  const Eigen::Vector3d d = x - leaf.point;
  const double h = leaf.axis.dot(d);
  const Eigen::Vector3d q = d - h * leaf.axis;
  return {Eigen::Vector2d(leaf.along.dot(q), swing.dot(q)), h};
}

struct Line {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX();  // unit
  [[nodiscard]] double distance(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = p - point;
    return std::abs(d.x() * dir.y() - d.y() * dir.x());
  }
};

// Least squares line through the points (their principal direction).
Line fit_line(const std::vector<Eigen::Vector2d>& pts) {
  Line l;
  for (const auto& p : pts) l.point += p;
  l.point /= static_cast<double>(pts.size());
  Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) c += (p - l.point) * (p - l.point).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c);
  l.dir = es.eigenvectors().col(1).normalized();
  return l;
}

std::vector<Eigen::Vector2d> inliers_of(const Line& l, const std::vector<Eigen::Vector2d>& pts) {
  std::vector<Eigen::Vector2d> in;
  for (const auto& p : pts)
    if (l.distance(p) <= kLineTolerance) in.push_back(p);
  return in;
}

// `l` refitted twice by least squares to its inliers among `pts` that `use` keeps; nullopt when
// fewer than kMinPlanePoints remain or `accept` rules the result out.
template <typename Use, typename Accept>
std::optional<Line> refitted(Line l, const std::vector<Eigen::Vector2d>& pts, Use use, Accept accept) {
  for (int i = 0; i < 2; ++i) {
    std::vector<Eigen::Vector2d> in = inliers_of(l, pts);
    std::erase_if(in, [&](const Eigen::Vector2d& p) { return !use(p); });
    if (in.size() < kMinPlanePoints) return std::nullopt;
    l = fit_line(in);
  }
  if (!accept(l)) return std::nullopt;
  return l;
}

// RANSAC over point pairs from a fixed-seed generator (the same input gives the same line), each
// line's inliers counted on an even subset, then two least-squares refits on all the inliers.
// `accept` rules out lines of the wrong direction or place.
template <typename Accept>
std::optional<Line> robust_line(const std::vector<Eigen::Vector2d>& pts, Accept accept) {
  if (pts.size() < kMinPlanePoints) return std::nullopt;
  std::uint64_t state = 0x9E3779B97F4A7C15ULL;
  auto next = [&] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return static_cast<std::size_t>(state % pts.size());
  };
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / kScoredPoints);
  std::optional<Line> best;
  std::size_t best_count = 0;
  for (int t = 0; t < kRansacTries; ++t) {
    const Eigen::Vector2d& a = pts[next()];
    const Eigen::Vector2d& b = pts[next()];
    const Eigen::Vector2d d = b - a;
    if (d.norm() < 0.05) continue;  // too close to define a direction
    const Line l{a, d.normalized()};
    if (!accept(l)) continue;
    std::size_t count = 0;
    for (std::size_t i = 0; i < pts.size(); i += stride) count += l.distance(pts[i]) <= kLineTolerance;
    if (count > best_count) {
      best_count = count;
      best = l;
    }
  }
  if (!best || best_count * stride < kMinPlanePoints) return std::nullopt;
  return refitted(*best, pts, [](const Eigen::Vector2d&) { return true; }, accept);
}

// `l` refitted on its inliers farther than `min_r` from the hinge (the origin); `l` itself when
// they are too few or the refit is not accepted.
template <typename Accept>
Line away_from_hinge(const Line& l, const std::vector<Eigen::Vector2d>& pts, double min_r, Accept accept) {
  const auto far = [&](const Eigen::Vector2d& p) { return p.norm() >= min_r; };
  return refitted(l, pts, far, accept).value_or(l);
}

}  // namespace

std::optional<LeafGeometry> leaf_geometry(const std::vector<Eigen::Vector3d>& closed_leaf_world, const Hinge& hinge) {
  LeafGeometry g;
  g.point = hinge.point;
  g.axis = hinge.axis.normalized();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  g.low = std::numeric_limits<double>::infinity();
  g.high = -std::numeric_limits<double>::infinity();
  for (const auto& x : closed_leaf_world) {
    const Eigen::Vector3d d = x - g.point;
    const double h = g.axis.dot(d);
    const Eigen::Vector3d q = d - h * g.axis;
    g.reach = std::max(g.reach, q.norm());
    g.low = std::min(g.low, h);
    g.high = std::max(g.high, h);
    sum += q;
  }
  if (g.reach < 0.10 || sum.norm() == 0.0) return std::nullopt;
  g.along = sum.normalized();
  return g;
}

WallMeasurement hinge_wall_angle(const std::vector<Eigen::Vector3d>& world_points, const LeafGeometry& leaf) {
  WallMeasurement m;
  // Positive turns about the axis move the leaf towards `swing`.
  const Eigen::Vector3d swing = leaf.axis.cross(leaf.along).normalized();
  std::vector<Eigen::Vector2d> wall, region;
  for (const auto& x : world_points) {
    if (!x.allFinite()) continue;
    const Projected p = project(x, leaf, swing);
    const double r = p.uv.norm();
    const bool above = p.h > leaf.high + 0.04;
    if (p.h > leaf.low + 0.05 && p.h < leaf.high + 0.35 && std::abs(p.uv.y()) < kWallBand &&
        (r > leaf.reach + kReachMargin || p.uv.x() < -0.04 || above)) {
      wall.push_back(p.uv);
      continue;
    }
    // The leaf's region: within its reach and height, from just behind the wall line round to past 90 deg.
    const double polar = std::atan2(p.uv.y(), p.uv.x()) / kDeg;
    if (p.h > leaf.low + 0.10 && p.h < leaf.high - 0.10 && r > 0.10 && r < leaf.reach - kReachMargin &&
        polar > -10.0 && polar < 105.0)
      region.push_back(p.uv);
  }
  const auto through_hinge = [&](const Line& l) { return l.distance(Eigen::Vector2d::Zero()) <= kHingeToLeafLine; };
  std::optional<Line> leaf_line = robust_line(region, through_hinge);
  if (leaf_line) leaf_line = away_from_hinge(*leaf_line, region, kNearHingeShare * leaf.reach, through_hinge);
  // A believed pose a few centimetres off puts the leaf's far edge beyond its reach, among the wall
  // points; a leaf opened less than the wall's 20 deg of leeway could then pass for the wall.
  if (leaf_line)
    std::erase_if(wall, [&](const Eigen::Vector2d& p) { return p.x() > 0.0 && leaf_line->distance(p) <= kLineTolerance; });
  const double max_off = std::sin(kWallOffAxisDeg * kDeg);
  const auto wall_line = robust_line(wall, [&](const Line& l) { return std::abs(l.dir.y()) <= max_off; });
  if (!wall_line) {
    m.why = fmt::format("the wall beside the leaf is not seen ({} points beyond its reach, need {} on one plane)",
                        wall.size(), kMinPlanePoints);
    return m;
  }
  if (!leaf_line) {
    m.why = fmt::format("the leaf is not seen as a plane through its hinge ({} points in its region)", region.size());
    m.leaf_hidden = region.size() >= kMinPlanePoints;
    return m;
  }
  Eigen::Vector2d w = wall_line->dir;
  if (w.x() < 0.0) w = -w;
  Eigen::Vector2d l = leaf_line->dir;
  const auto on_leaf = inliers_of(*leaf_line, region);
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& p : on_leaf) centre += p;
  centre /= static_cast<double>(on_leaf.size());
  if (l.dot(centre) < 0.0) l = -l;  // from the hinge out across the leaf
  WallAngle a;
  a.angle_deg = std::atan2(w.x() * l.y() - w.y() * l.x(), w.dot(l)) / kDeg;
  a.wall_points = inliers_of(*wall_line, wall).size();
  a.leaf_points = on_leaf.size();
  a.leaf_fitness = static_cast<double>(on_leaf.size()) / static_cast<double>(region.size());
  if (a.leaf_fitness < kMinLeafShare) {
    m.why = fmt::format("the leaf's region is mostly something else: {:.0f} % of its points on the leaf's plane, need {:.0f} %",
                        100.0 * a.leaf_fitness, 100.0 * kMinLeafShare);
    m.leaf_hidden = true;
    return m;
  }
  m.angle = a;
  return m;
}

}  // namespace cbostm::pose_detail
