#include "hinge_wall_angle.hpp"
#include "normals.hpp"
#include "point_to_plane.hpp"
#include "rotation_hypotheses.hpp"
#include "support_plane.hpp"
#include "surface_lookup.hpp"
#include "view_coverage.hpp"
#include "voxel_thin.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/pose/pose_estimator.hpp>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>

namespace cbostm {
namespace {

using pose_detail::PreparedReference;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kLookupCell = 0.01;       // [m] nearest-surface grid
constexpr double kNormalRadius = 0.03;     // [m] for references without normals
constexpr double kSupportTolerance = 0.03;  // [m] a pose "rests on the floor" within this
constexpr double kFloorBand = 0.03;         // [m] above the support band's middle, still floor (noise)
constexpr double kCoverageCell = 0.01;     // [m] observed-point grid of the view-coverage test
constexpr double kCoverageReach = 0.02;    // [m] a model point this near an observed one was seen
constexpr double kCoverageMargin = 0.02;   // [m] the crop's edge is left out of the test
constexpr std::size_t kCoverageStride = 3;
constexpr double kUnseenWeight = 1.0;                  // per unit of unseen share, against the fit score in [0, 1]
constexpr double kFloorShareToDrop = 0.3;  // of the crop's points
constexpr double kConvergedMetres = 5e-3;  // still moving more than this after all iterations: not converged
constexpr double kConvergedRadians = 1.0 * kDeg;

void check_options(const PoseOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw Error(fmt::format("pose options: {} = {} must be positive", name, v));
  };
  positive(o.voxel, "voxel");
  positive(o.max_correspondence, "max_correspondence");
  positive(o.inlier_distance, "inlier_distance");
  positive(o.yaw_step_deg, "yaw_step_deg");
  if (o.full_hypotheses < 1 || o.keep < 1 || o.iterations < 1 || o.coarse_iterations < 0 || o.coarse_points < 6 ||
      o.max_points < o.min_points)
    throw Error("pose options: full_hypotheses, keep and iterations must be >= 1, coarse_points >= 6, "
                "max_points >= min_points");
  if (!(o.min_fitness >= 0.0 && o.min_fitness <= 1.0))
    throw Error(fmt::format("pose options: min_fitness = {} is not in [0, 1]", o.min_fitness));
  if (o.hinge) {
    if (!(o.hinge->hinge.axis.norm() > 0.0)) throw Error("pose options: hinge axis has zero length");
    positive(o.hinge->step_deg, "hinge.step_deg");
    if (!(o.hinge->max_deg >= o.hinge->min_deg))
      throw Error(fmt::format("pose options: hinge range [{}, {}] is empty", o.hinge->min_deg, o.hinge->max_deg));
  }
}

// About n of the points, evenly spread over their order (the voxel order follows the image rows).
std::vector<Eigen::Vector3d> strided(const std::vector<Eigen::Vector3d>& pts, std::size_t n) {
  if (pts.size() <= n) return pts;
  std::vector<Eigen::Vector3d> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(pts[i * pts.size() / n]);
  return out;
}

// One starting point of the search and where it ends up.
struct Candidate {
  Eigen::Isometry3d O_T_W = Eigen::Isometry3d::Identity();
  double theta = 0.0;  // [rad] hinge mode
  pose_detail::Fit fit;
  pose_detail::Step last;
};

}  // namespace

struct PoseEstimator::Impl {
  PoseReference reference;
  PoseOptions options;
  PreparedReference prepared;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of the reference, in O
  double diameter = 0.0;                               // [m] of the reference's bounding box
  pose_detail::HingeModel hinge;
  std::optional<pose_detail::LeafGeometry> leaf;  // hinged: the closed leaf, for the angle against the wall

  static PreparedReference prepare(const PoseReference& ref, const PoseOptions& options) {
    std::vector<Eigen::Vector3d> points, normals;
    if (ref.normals.empty()) {
      // Recorded clouds are dense and noisy: thin them, then estimate normals.
      points = pose_detail::voxel_thin(ref.points, std::min(options.voxel, kLookupCell) / 2.0);
      normals = pose_detail::estimate_normals(points, kNormalRadius);
    } else {
      if (ref.normals.size() != ref.points.size())
        throw Error(fmt::format("pose reference {}: {} normals for {} points", ref.source, ref.normals.size(),
                                ref.points.size()));
      for (std::size_t i = 0; i < ref.points.size(); ++i) {
        if (!ref.points[i].allFinite() || !ref.normals[i].allFinite() || ref.normals[i].norm() == 0.0f) continue;
        points.push_back(ref.points[i].cast<double>());
        normals.push_back(ref.normals[i].cast<double>().normalized());
      }
    }
    if (points.size() < 10)
      throw Error(fmt::format("pose reference {}: {} usable points; need at least 10", ref.source, points.size()));
    pose_detail::SurfaceLookup lookup(points, kLookupCell, options.max_correspondence + 0.05);
    return PreparedReference{std::move(points), std::move(normals), std::move(lookup), !ref.normals.empty() && ref.outward_normals};
  }

  Impl(PoseReference ref, PoseOptions opt)
      : reference(std::move(ref)), options(opt), prepared((check_options(options), prepare(reference, options))) {
    for (const auto& p : prepared.points) centroid += p;
    centroid /= static_cast<double>(prepared.points.size());
    Eigen::AlignedBox3d box;
    for (const auto& p : prepared.points) box.extend(p);
    diameter = box.diagonal().norm();
    if (options.hinge) {
      hinge.point = options.hinge->hinge.point;
      hinge.axis = options.hinge->hinge.axis.normalized();
      hinge.W_T_O0 = reference.W_T_O;
      if (options.hinge->angle_from_wall) {
        std::vector<Eigen::Vector3d> closed;
        closed.reserve(prepared.points.size());
        for (const auto& p : prepared.points) closed.push_back(reference.W_T_O * p);
        // The reference must be the leaf alone (a model): a recorded crop's wall would count as leaf.
        leaf = pose_detail::leaf_geometry(closed, options.hinge->hinge);
      }
    }
  }

  std::vector<Candidate> starts(const Eigen::Vector3d& observed_centroid) const {
    std::vector<Candidate> out;
    if (options.hinge) {
      for (double a = options.hinge->min_deg; a <= options.hinge->max_deg + 1e-9; a += options.hinge->step_deg) {
        Candidate c;
        c.theta = a * kDeg;
        out.push_back(c);
      }
      return out;
    }
    const Eigen::Matrix3d R_ref = reference.W_T_O.linear();
    std::vector<Eigen::Matrix3d> rotations;
    if (options.search == RotationSearch::nearby) rotations = {R_ref};
    else rotations = pose_detail::yaw_turns(R_ref, options.yaw_step_deg);
    if (options.search == RotationSearch::full)
      for (const auto& R : pose_detail::spread_rotations(options.full_hypotheses)) rotations.push_back(R);
    for (const Eigen::Matrix3d& R : rotations) {
      // Centroids matched: the view shows the near side only, which the first ICP steps correct.
      Eigen::Isometry3d W_T_O = Eigen::Isometry3d::Identity();
      W_T_O.linear() = R;
      W_T_O.translation() = observed_centroid - R * centroid;
      Candidate c;
      c.O_T_W = W_T_O.inverse();
      out.push_back(c);
    }
    return out;
  }

  pose_detail::Step step(const std::vector<Eigen::Vector3d>& pts, Candidate& c, double max_dist,
                         pose_detail::Viewpoint vp) const {
    const double huber = options.inlier_distance / 2.0;
    if (options.hinge) {
      const pose_detail::Step s = pose_detail::step_hinge(prepared, pts, hinge, c.theta, max_dist, huber, vp);
      c.O_T_W = hinge.W_T_O(c.theta).inverse();
      return s;
    }
    return pose_detail::step_free(prepared, pts, c.O_T_W, max_dist, huber, vp);
  }

  void refine(const std::vector<Eigen::Vector3d>& pts, Candidate& c, pose_detail::Viewpoint vp) const {
    double max_dist = options.max_correspondence;
    for (int it = 0; it < options.iterations; ++it) {
      c.last = step(pts, c, max_dist, vp);
      const bool at_final = max_dist <= options.inlier_distance * 1.0001;
      if (at_final && c.last.translation < kConvergedMetres / 10 && c.last.rotation < kConvergedRadians / 10) break;
      max_dist = std::max(options.inlier_distance, max_dist * 0.7);
    }
    c.fit = pose_detail::evaluate_fit(prepared, pts, c.O_T_W, options.inlier_distance, vp);
  }

  // Equal up to one of the reference's symmetries: the same pose, no second opinion.
  bool same_pose(const Candidate& a, const Candidate& b) const {
    auto close = [](const Eigen::Isometry3d& D) {
      return D.translation().norm() < 0.02 && Eigen::AngleAxisd(D.linear()).angle() < 3.0 * kDeg;
    };
    const Eigen::Isometry3d W_T_Ob = b.O_T_W.inverse();
    if (close(a.O_T_W * W_T_Ob)) return true;
    if (options.hinge) return false;
    for (const Eigen::Isometry3d& S : reference.symmetries)
      if (close(a.O_T_W * W_T_Ob * S)) return true;
    return false;
  }

  PoseResult estimate(const std::vector<Eigen::Vector3f>& world_points,
                      const std::optional<Eigen::Vector3d>& viewpoint, const std::optional<AreaBox>& crop) const {
    PoseResult result;
    const pose_detail::Viewpoint vp = viewpoint ? &*viewpoint : nullptr;
    std::vector<Eigen::Vector3d> pts = pose_detail::voxel_thin(world_points, options.voxel);
    std::optional<pose_detail::WallAngle> wall;
    if (leaf) {
      pose_detail::WallMeasurement m = pose_detail::hinge_wall_angle(pts, *leaf);
      if (m.leaf_hidden) {
        result.reason = "leaf not seen: " + m.why;
        result.wall_reason = std::move(m.why);
        return result;
      }
      wall = m.angle;
      result.wall_reason = std::move(m.why);
      if (wall && !(wall->angle_deg >= options.hinge->min_deg - 10.0 && wall->angle_deg <= options.hinge->max_deg + 10.0)) {
        result.wall_reason =
            fmt::format("the angle against the wall, {:.1f} deg, is outside the hinge's range", wall->angle_deg);
        wall.reset();
      }
    }
    // The closed leaf turned by its angle against the wall; also when the fit against the hinge
    // failed (a believed sensor pose off by a few centimetres puts the leaf away from the hinge).
    // `fitness`, `rmse`: of the fit against the hinge when it passed, else the leaf plane's share.
    auto from_wall = [&](PoseResult& r, double fitness, double rmse) {
      PoseEstimate pose;
      const double theta = wall->angle_deg;
      pose.W_T_O = hinge.W_T_O(theta * kDeg);
      pose.fitness = fitness;
      pose.rmse = rmse;
      pose.angle_deg = theta;
      r.pose = pose;
      r.reason.clear();
      r.angle_from_wall = true;
      r.equivalent = {pose.W_T_O};
      return r;
    };
    if (options.hinge && crop) {
      const Eigen::Isometry3d A_T_W = crop->W_T_A().inverse();
      const Eigen::Vector3d half = crop->size / 2.0;
      std::erase_if(pts, [&](const Eigen::Vector3d& p) { return ((A_T_W * p).cwiseAbs() - half).maxCoeff() > 0.0; });
    }
    std::optional<pose_detail::SupportPlane> support;
    if (!options.hinge) support = pose_detail::find_support_plane(pts, diameter);
    // A floor that makes up much of the crop (the believed sensor pose tilts it in) would hold the
    // fit on itself: drop it then, whatever the option says.
    if (support && (options.drop_support_plane || support->share > kFloorShareToDrop))
      result.support_points = pose_detail::drop_support(pts, *support);
    if (pts.size() > options.max_points) pts = strided(pts, options.max_points);
    result.points = pts.size();
    if (pts.size() < options.min_points) {
      result.reason = fmt::format("too few points: {} after thinning to {:.3f} m voxels, need {}", pts.size(),
                                  options.voxel, options.min_points);
      return wall ? from_wall(result, wall->leaf_fitness, 0.0) : result;
    }
    Eigen::Vector3d c_obs = Eigen::Vector3d::Zero();
    for (const auto& p : pts) c_obs += p;
    c_obs /= static_cast<double>(pts.size());

    // Coarse: a few ICP steps from every start on a strided subset, scored by the truncated distance.
    const std::vector<Eigen::Vector3d> subset = strided(pts, options.coarse_points);
    std::vector<Candidate> cands = starts(c_obs);
    for (Candidate& c : cands) {
      double max_dist = options.max_correspondence;
      for (int it = 0; it < options.coarse_iterations; ++it) {
        step(subset, c, max_dist, vp);
        max_dist = std::max(options.inlier_distance, max_dist * 0.8);
      }
      c.fit = pose_detail::evaluate_fit(prepared, subset, c.O_T_W, options.inlier_distance, vp);
    }
    std::stable_sort(cands.begin(), cands.end(),
                     [](const Candidate& a, const Candidate& b) { return a.fit.score < b.fit.score; });

    // Fine: the best distinct starts on all points; the lowest truncated distance wins.
    std::vector<Candidate> kept;
    for (const Candidate& c : cands) {
      if (static_cast<int>(kept.size()) >= options.keep) break;
      if (std::none_of(kept.begin(), kept.end(), [&](const Candidate& k) { return same_pose(k, c); }))
        kept.push_back(c);
    }
    for (Candidate& c : kept) refine(pts, c, vp);
    // What each refined pose would show the camera and was not seen: it tells a box from the same
    // box lying on another face, which fits the seen points almost as well (src/pose/view_coverage.hpp).
    std::optional<pose_detail::ObservedCells> observed;
    if (vp && prepared.outward && !options.hinge) observed.emplace(pts, kCoverageCell, kCoverageReach);
    auto unseen = [&](const Candidate& c) {
      return observed ? kUnseenWeight * pose_detail::unseen_share(prepared, c.O_T_W.inverse(), *viewpoint, *observed,
                                                                 crop, kCoverageMargin, kCoverageStride)
                      : 0.0;
    };
    std::vector<double> rank(kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i) {
      rank[i] = kept[i].fit.score + unseen(kept[i]);
      if (support && options.rests_on_support && !options.hinge) {
        const Eigen::Isometry3d W_T_O = kept[i].O_T_W.inverse();
        double lowest = std::numeric_limits<double>::infinity();
        for (const auto& p : prepared.points) lowest = std::min(lowest, support->height_above(W_T_O * p));
        if (std::abs(lowest) > kSupportTolerance) rank[i] += 1.0;  // scores are in [0, 1]
      }
    }
    const Candidate best = kept[static_cast<std::size_t>(std::min_element(rank.begin(), rank.end()) - rank.begin())];
    result.converged_step = best.last.translation;

    if (best.last.translation > kConvergedMetres || best.last.rotation > kConvergedRadians) {
      result.reason = fmt::format("did not converge: last step {:.1f} mm, {:.2f} deg after {} iterations",
                                  best.last.translation * 1e3, best.last.rotation / kDeg, options.iterations);
      return wall ? from_wall(result, wall->leaf_fitness, 0.0) : result;
    }
    // The floor kept in the crop is no part of the object: the fitness counts the points above it.
    pose_detail::Fit fit = best.fit;
    if (support && result.support_points == 0) {
      std::vector<Eigen::Vector3d> above;
      for (const auto& p : pts)
        if (support->height_above(p) >= kFloorBand) above.push_back(p);
      if (above.size() >= options.min_points)
        fit = pose_detail::evaluate_fit(prepared, above, best.O_T_W, options.inlier_distance, vp);
    }
    if (fit.fitness < options.min_fitness) {
      result.reason = fmt::format("fitness too low: {:.2f} of {} points within {:.3f} m of the reference, need {:.2f}",
                                  fit.fitness, pts.size(), options.inlier_distance, options.min_fitness);
      return wall ? from_wall(result, wall->leaf_fitness, 0.0) : result;
    }

    // Symmetric reference: report the equivalent pose whose rotation is nearest the reference's.
    const Eigen::Isometry3d W_T_O = best.O_T_W.inverse();
    std::vector<Eigen::Isometry3d> equivalent = {W_T_O};
    if (!options.hinge)
      for (const Eigen::Isometry3d& S : reference.symmetries) equivalent.push_back(W_T_O * S);
    const Eigen::Matrix3d R_ref = reference.W_T_O.linear();
    std::stable_sort(equivalent.begin(), equivalent.end(), [&](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
      return rotation_angle_deg(R_ref, a.linear()) < rotation_angle_deg(R_ref, b.linear()) - 1e-9;
    });
    PoseEstimate pose;
    pose.W_T_O = equivalent.front();
    pose.fitness = fit.fitness;
    pose.rmse = fit.rmse;
    if (options.hinge) pose.angle_deg = best.theta / kDeg;
    else pose.symmetries = reference.symmetries;
    result.pose = pose;
    result.equivalent = std::move(equivalent);
    if (wall) from_wall(result, pose.fitness, pose.rmse);
    return result;
  }
};

PoseEstimator::PoseEstimator(PoseReference reference, PoseOptions options)
    : impl_(std::make_unique<Impl>(std::move(reference), options)) {}
PoseEstimator::~PoseEstimator() = default;
PoseEstimator::PoseEstimator(PoseEstimator&&) noexcept = default;
PoseEstimator& PoseEstimator::operator=(PoseEstimator&&) noexcept = default;

PoseResult PoseEstimator::estimate(const std::vector<Eigen::Vector3f>& world_points,
                                   const std::optional<Eigen::Vector3d>& viewpoint,
                                   const std::optional<AreaBox>& crop) const {
  return impl_->estimate(world_points, viewpoint, crop);
}
const PoseReference& PoseEstimator::reference() const { return impl_->reference; }
const PoseOptions& PoseEstimator::options() const { return impl_->options; }

AreaBox with_wall_context(const AreaBox& area) {
  constexpr double kWallContext = 0.5;  // [m] each way
  AreaBox wide = area;
  wide.size.x() += 2.0 * kWallContext;
  wide.size.y() += 2.0 * kWallContext;
  return wide;
}

PoseResult estimate_pose(const std::vector<Eigen::Vector3f>& world_points, const PoseReference& reference,
                         const PoseOptions& options, const std::optional<Eigen::Vector3d>& viewpoint,
                         const std::optional<AreaBox>& crop) {
  return PoseEstimator(reference, options).estimate(world_points, viewpoint, crop);
}

}  // namespace cbostm
