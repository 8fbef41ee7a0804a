#include "static_fit.hpp"

#include "normals.hpp"

#include <cbostm/core/error.hpp>

#include <fmt/format.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace cbostm::pose_detail {
namespace {

bool inside(const Eigen::Vector3d& p_A, const Eigen::Vector3d& half) {
  return std::abs(p_A.x()) <= half.x() && std::abs(p_A.y()) <= half.y() && std::abs(p_A.z()) <= half.z();
}

}  // namespace

void check_options(const RegistrationOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw Error(fmt::format("registration: {} must be > 0 (is {})", name, v));
  };
  positive(o.voxel, "voxel");
  positive(o.inlier, "inlier");
  positive(o.max_correspondence, "max_correspondence");
  positive(o.final_correspondence, "final_correspondence");
  positive(o.prior_rotation_deg, "prior_rotation_deg");
  positive(o.prior_translation, "prior_translation");
  positive(o.point_sigma, "point_sigma");
  positive(o.point_correlation, "point_correlation");
  positive(o.slack_rotation_deg, "slack_rotation_deg");
  positive(o.slack_translation, "slack_translation");
  if (!(o.margin >= 0.0) || o.margin > 5.0) throw Error(fmt::format("registration: margin {} m is not in 0..5", o.margin));
  if (o.iterations < 1 || o.iterations > 1000) throw Error(fmt::format("registration: iterations {} is not in 1..1000", o.iterations));
}

std::vector<Eigen::Vector3d> shell_points(const FrameView& frame, const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                          double reach, const RegistrationOptions& options) {
  const Eigen::Isometry3d W_T_A = area.W_T_A();
  const Eigen::Isometry3d A_T_S = W_T_A.inverse() * W_T_S;
  const Eigen::Vector3d half = area.size / 2.0;
  const Eigen::Vector3d outer = half.array() + reach;
  const Eigen::Vector3d inner = half.array() + options.gap;
  const Eigen::Matrix3d L_R_A = W_T_A.linear();  // L has the world's axes, the area's centre
  const double inv = 1.0 / options.voxel;
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
  };
  std::unordered_map<Eigen::Vector3i, std::size_t, VoxelKeyHash> index;
  std::vector<Cell> cells;
  // An organised frame is read every `stride` pixels: at the range of a patrol stop its points
  // are millimetres apart, and a voxel of centimetres needs only a few of them.
  const std::uint32_t stride = frame.organised() ? static_cast<std::uint32_t>(std::max(1, options.pixel_stride)) : 1;
  const std::uint32_t width = frame.width(), rows = frame.organised() ? frame.height() : 1;
  const std::size_t columns = frame.organised() ? width : frame.size();
  for (std::uint32_t row = 0; row < rows; row += stride) {
    for (std::size_t col = 0; col < columns; col += stride) {
      const Eigen::Vector3f p = frame.point(static_cast<std::size_t>(row) * width + col);
      if (!p.allFinite()) continue;
      const Eigen::Vector3d p_A = A_T_S * p.cast<double>();
      if (!inside(p_A, outer) || (options.gap >= 0.0 && inside(p_A, inner))) continue;
      const Eigen::Vector3d p_L = L_R_A * p_A;
      const Eigen::Vector3i key((p_L * inv).array().floor().cast<int>());
      const auto [it, added] = index.try_emplace(key, cells.size());
      if (added) cells.emplace_back();
      cells[it->second].sum += p_L;
      ++cells[it->second].n;
    }
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(cells.size());
  for (const Cell& c : cells) out.push_back(c.sum / c.n);
  return out;
}

StaticTarget prepare_target(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals,
                            const RegistrationOptions& options) {
  if (normals.size() != points.size()) normals = estimate_normals(points, 2.5 * options.voxel);
  SurfaceLookup lookup(points, std::min(0.02, options.voxel), options.max_correspondence + 0.05);
  return {std::move(points), std::move(normals), std::move(lookup)};
}

Twist twist_of(const Eigen::Isometry3d& C) {
  const Eigen::AngleAxisd aa(C.linear());
  Twist xi;
  xi.head<3>() = aa.angle() * aa.axis();
  xi.tail<3>() = C.translation();
  return xi;
}

Eigen::Isometry3d motion_of(const Twist& xi) {
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  const double angle = xi.head<3>().norm();
  if (angle > 0.0) D.linear() = Eigen::AngleAxisd(angle, xi.head<3>() / angle).toRotationMatrix();
  D.translation() = xi.tail<3>();
  return D;
}

Information adjoint(const Eigen::Isometry3d& S_T_L) {
  const Eigen::Matrix3d R = S_T_L.linear();
  const Eigen::Vector3d t = S_T_L.translation();
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  Information J = Information::Zero();
  J.topLeftCorner<3, 3>() = R;
  J.bottomLeftCorner<3, 3>() = tx * R;
  J.bottomRightCorner<3, 3>() = R;
  return J;
}

LocalPrior local_prior(const Eigen::Isometry3d& L_T_S, const Twist& xi_S, const Information& information_S) {
  const Information J = adjoint(L_T_S.inverse());  // xi_S = J xi_L
  LocalPrior p;
  p.xi = J.inverse() * xi_S;
  p.information = J.transpose() * information_S * J;
  p.sensor = L_T_S.translation();
  return p;
}

StaticFit fit_static(const StaticTarget& target, const std::vector<Eigen::Vector3d>& points,
                     const RegistrationOptions& options, const LocalPrior& pr) {
  StaticFit fit;
  // From what the prior expects (a robot's known mount error), not from the believed pose: the
  // capture range then needs to cover only what the prior does not know.
  Eigen::Isometry3d C = motion_of(pr.xi);
  const double kernel = options.inlier * 2.0 / 3.0;
  // Points are not independent (neighbours share the sensor's errors): each counts as 1/correlation.
  const double scale = 1.0 / (options.point_sigma * options.point_sigma * options.point_correlation);
  Information H_points = Information::Zero();
  for (int it = 0; it < options.iterations; ++it) {
    // Pairs are sought far at first, then only near: what stands by the static part (a box, a
    // leaf swung out, the object itself) pulls at the start and is dropped once the fit is close.
    const double t = options.iterations > 1 ? std::min(1.0, 2.0 * it / (options.iterations - 1.0)) : 1.0;
    const double corr = options.max_correspondence + t * (options.final_correspondence - options.max_correspondence);
    const double max2 = corr * corr;
    Information H = Information::Zero();
    Twist g = Twist::Zero();
    std::size_t used = 0;
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d x = C * p;
      const int k = target.lookup.nearest(x);
      if (k < 0) continue;
      const Eigen::Vector3d& q = target.points[static_cast<std::size_t>(k)];
      if ((x - q).squaredNorm() > max2) continue;
      const Eigen::Vector3d& nq = target.normals[static_cast<std::size_t>(k)];
      const double r = nq.dot(x - q);
      Twist J;
      J.head<3>() = x.cross(nq);
      J.tail<3>() = nq;
      // Geman-McClure: a point far off its plane barely counts.
      const double u = r / kernel;
      const double w = 1.0 / ((1.0 + u * u) * (1.0 + u * u));
      H.noalias() += w * J * J.transpose();
      g.noalias() += w * J * r;
      ++used;
    }
    if (used < 6) break;
    H_points = scale * H;
    // The most likely correction given the points and the prior: where the static part does not
    // pin a direction down (a bare wall fixes three of six), the prior keeps it.
    const Twist xi = twist_of(C);
    const Information A = H_points + pr.information;
    const Twist b = scale * g + pr.information * (xi - pr.xi);
    const Twist d = -A.ldlt().solve(b);
    if (!d.allFinite()) break;
    C = motion_of(d) * C;
    if (t >= 1.0 && d.tail<3>().norm() < 1e-5 && d.head<3>().norm() < 1e-5) break;
  }
  fit.information = H_points;
  // Directions the points fix better than the prior does.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Information> eig(H_points + pr.information, pr.information);
  for (int i = 0; i < 6; ++i)
    if (eig.eigenvalues()[i] > 2.0) ++fit.fixed_directions;
  fit.correction = C;
  const double rotation_deg = Eigen::AngleAxisd(C.linear()).angle() * 180.0 / std::numbers::pi;
  fit.within_bounds =
      (C * pr.sensor - pr.sensor).norm() <= options.max_translation && rotation_deg <= options.max_rotation_deg;

  std::size_t inliers = 0;
  double sum2 = 0.0;
  const double near2 = 4.0 * options.voxel * options.voxel;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d x = C * p;
    const int k = target.lookup.nearest(x);
    if (k < 0) continue;
    const Eigen::Vector3d& q = target.points[static_cast<std::size_t>(k)];
    if ((x - q).squaredNorm() > near2) continue;
    const double r = target.normals[static_cast<std::size_t>(k)].dot(x - q);
    if (std::abs(r) > options.inlier) continue;
    ++inliers;
    sum2 += r * r;
  }
  fit.fitness = points.empty() ? 0.0 : static_cast<double>(inliers) / static_cast<double>(points.size());
  fit.rmse = inliers ? std::sqrt(sum2 / static_cast<double>(inliers)) : 0.0;
  return fit;
}

}  // namespace cbostm::pose_detail
