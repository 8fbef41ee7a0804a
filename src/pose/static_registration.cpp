#include <cbostm/pose/static_registration.hpp>

#include "static_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <tuple>
#include <unordered_map>

namespace cbostm {
namespace {

using pose_detail::StaticTarget;

// L (world axes, origin at the area's centre) to W and back.
Eigen::Isometry3d W_T_L(const AreaBox& area) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = area.center;
  return T;
}

// The voxels of the aligned shells that hold points in at least `share` of them, one mean point each.
std::vector<Eigen::Vector3d> static_voxels(const std::vector<std::vector<Eigen::Vector3d>>& shells,
                                           const std::vector<Eigen::Isometry3d>& C, const std::vector<bool>& use,
                                           const AreaBox& area, const RegistrationOptions& options) {
  const double voxel = options.voxel, share = options.static_share;
  // Inside the area most voxels change with the state (a leaf, the extinguisher itself); what is
  // there in nearly every frame of every state (the jambs, the wall behind) is static too.
  const Eigen::Matrix3d A_R_L = area.W_T_A().linear().transpose();
  const Eigen::Vector3d half = area.size / 2.0;
  auto in_area = [&](const Eigen::Vector3d& x_L) {
    const Eigen::Vector3d a = A_R_L * x_L;
    return std::abs(a.x()) <= half.x() && std::abs(a.y()) <= half.y() && std::abs(a.z()) <= half.z();
  };
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int points = 0;
    int frames = 0;
    std::size_t last = static_cast<std::size_t>(-1);
  };
  std::unordered_map<Eigen::Vector3i, Cell, pose_detail::VoxelKeyHash> cells;
  std::size_t used = 0;
  for (std::size_t f = 0; f < shells.size(); ++f) {
    if (!use[f]) continue;
    ++used;
    for (const Eigen::Vector3d& p : shells[f]) {
      const Eigen::Vector3d x = C[f] * p;
      Cell& c = cells[Eigen::Vector3i((x / voxel).array().floor().cast<int>())];
      c.sum += x;
      ++c.points;
      if (c.last != f) {
        c.last = f;
        ++c.frames;
      }
    }
  }
  const double need = std::max(1.0, share * static_cast<double>(used));
  const double need_inside = std::max(1.0, options.inside_static_share * static_cast<double>(used));
  std::vector<std::pair<Eigen::Vector3i, Eigen::Vector3d>> kept;
  for (const auto& [key, c] : cells) {
    const Eigen::Vector3d mean = c.sum / c.points;
    if (c.frames >= (in_area(mean) ? need_inside : need)) kept.emplace_back(key, mean);
  }
  // Key order, so that the reference does not depend on hashing.
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) {
    return std::tie(a.first.z(), a.first.y(), a.first.x()) < std::tie(b.first.z(), b.first.y(), b.first.x());
  });
  std::vector<Eigen::Vector3d> out;
  out.reserve(kept.size());
  for (const auto& k : kept) out.push_back(k.second);
  return out;
}

Information6d diagonal(double rotation_deg, double translation) {
  const double r = rotation_deg * std::numbers::pi / 180.0;
  Information6d D = Information6d::Zero();
  D.diagonal() << r * r, r * r, r * r, translation * translation, translation * translation, translation * translation;
  return D;
}

// The error of a robot's mount before any of its frames is seen, as information in S.
Information6d mount_information(const RegistrationOptions& o) {
  return diagonal(o.prior_rotation_deg, o.prior_translation).inverse();
}

// How far the base pose strays from frame to frame (x, y, yaw on the floor), as a covariance in S.
Information6d localisation_covariance(const Eigen::Isometry3d& W_T_S, const RegistrationOptions& o) {
  const Eigen::Matrix3d S_R_W = W_T_S.linear().transpose();
  const Eigen::Vector3d up = S_R_W * Eigen::Vector3d::UnitZ();
  const double yaw = o.localisation_yaw_deg * std::numbers::pi / 180.0;
  Information6d C = diagonal(o.slack_rotation_deg, o.slack_translation);
  C.topLeftCorner<3, 3>() += yaw * yaw * up * up.transpose();
  const Eigen::Matrix3d floor = Eigen::Matrix3d::Identity() - up * up.transpose();
  C.bottomRightCorner<3, 3>() += o.localisation_xy * o.localisation_xy * floor;
  return C;
}

// The prior of one frame, in L: the robot's mount estimate (or none) and its localisation error.
pose_detail::LocalPrior frame_prior(const Eigen::Isometry3d& L_T_S, const Eigen::Isometry3d& W_T_S,
                                    const MountPrior& mount, const RegistrationOptions& o) {
  const Information6d covariance = mount.information.inverse() + localisation_covariance(W_T_S, o);
  return pose_detail::local_prior(L_T_S, pose_detail::twist_of(mount.mount), covariance.inverse());
}

MountPrior unknown_mount(const RegistrationOptions& o) { return {Eigen::Isometry3d::Identity(), mount_information(o), 0}; }

}  // namespace

StaticReferenceBuilder::StaticReferenceBuilder(const AreaBox& area, const RegistrationOptions& options)
    : area_(area), options_(options) {
  pose_detail::check_options(options);
}

void StaticReferenceBuilder::add(const FrameView& frame, const Eigen::Isometry3d& W_T_S) {
  shells_.push_back(pose_detail::shell_points(frame, W_T_S, area_, options_.margin, options_));
  poses_.push_back(W_T_S);
}

StaticReference StaticReferenceBuilder::build(std::vector<Eigen::Isometry3d>* corrections) const {
  const std::size_t n = shells_.size();
  std::vector<Eigen::Isometry3d> C(n, Eigen::Isometry3d::Identity());
  std::vector<bool> use(n, false);
  StaticReference ref;
  if (corrections) *corrections = C;
  // The frame showing the most of the shell is the first reference; the others are aligned to it,
  // then twice to the static voxels of all of them.
  std::size_t anchor = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (shells_[i].size() > shells_[anchor].size()) anchor = i;
  if (n == 0 || shells_[anchor].size() < options_.min_points) return ref;
  StaticTarget target = pose_detail::prepare_target(shells_[anchor], {}, options_);
  std::vector<Eigen::Vector3d> voxels;
  for (int round = 0; round < 3; ++round) {
    for (std::size_t i = 0; i < n; ++i) {
      use[i] = false;
      if (shells_[i].size() < options_.min_points) continue;
      // Each round starts from the frame's believed pose: a bad round cannot carry over.
      const pose_detail::LocalPrior prior =
          frame_prior(W_T_L(area_).inverse() * poses_[i], poses_[i], unknown_mount(options_), options_);
      const pose_detail::StaticFit fit = pose_detail::fit_static(target, shells_[i], options_, prior);
      if (!fit.within_bounds || fit.fitness < options_.min_fitness) continue;
      C[i] = fit.correction;
      use[i] = true;
    }
    use[anchor] = true;
    if (round == 0) C[anchor] = Eigen::Isometry3d::Identity();
    // Where the frames believed they were, on average: no frame's own error becomes the reference's.
    std::vector<Eigen::Isometry3d> used;
    for (std::size_t i = 0; i < n; ++i)
      if (use[i]) used.push_back(C[i]);
    const Eigen::Isometry3d M_inv = mean_motion(used).inverse();
    for (std::size_t i = 0; i < n; ++i)
      if (use[i]) C[i] = M_inv * C[i];
    voxels = static_voxels(shells_, C, use, area_, options_);
    if (voxels.size() < options_.min_points) return ref;
    target = pose_detail::prepare_target(voxels, {}, options_);
  }
  const Eigen::Isometry3d W_L = W_T_L(area_);
  ref.points.reserve(voxels.size());
  ref.normals.reserve(voxels.size());
  for (std::size_t i = 0; i < target.points.size(); ++i) {
    ref.points.push_back((W_L * target.points[i]).cast<float>());
    ref.normals.push_back(target.normals[i].cast<float>());
  }
  ref.frames = static_cast<std::size_t>(std::count(use.begin(), use.end(), true));
  if (corrections) {
    for (std::size_t i = 0; i < n; ++i)
      (*corrections)[i] = use[i] ? W_L * C[i] * W_L.inverse() : Eigen::Isometry3d::Identity();
  }
  return ref;
}

struct StaticRegistration::Prepared {
  AreaBox area;
  StaticReference reference;
  RegistrationOptions options;
  std::optional<StaticTarget> target;  // none for an empty reference
};

StaticRegistration::StaticRegistration(const AreaBox& area, StaticReference reference, const RegistrationOptions& options)
    : p_(std::make_unique<Prepared>()) {
  pose_detail::check_options(options);
  p_->area = area;
  p_->options = options;
  if (!reference.empty()) {
    const Eigen::Isometry3d L_W = W_T_L(area).inverse();
    std::vector<Eigen::Vector3d> points, normals;
    points.reserve(reference.points.size());
    normals.reserve(reference.points.size());
    for (std::size_t i = 0; i < reference.points.size(); ++i) {
      points.push_back(L_W * reference.points[i].cast<double>());
      if (i < reference.normals.size()) normals.push_back(reference.normals[i].cast<double>());
    }
    if (reference.normals.size() != reference.points.size()) normals.clear();
    p_->target = pose_detail::prepare_target(std::move(points), std::move(normals), options);
  }
  p_->reference = std::move(reference);
}

StaticRegistration::~StaticRegistration() = default;
StaticRegistration::StaticRegistration(StaticRegistration&&) noexcept = default;
StaticRegistration& StaticRegistration::operator=(StaticRegistration&&) noexcept = default;
const StaticReference& StaticRegistration::reference() const { return p_->reference; }
const AreaBox& StaticRegistration::area() const { return p_->area; }

FrameRegistration StaticRegistration::register_frame(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                                     const MountPrior* mount) const {
  const RegistrationOptions& options = p_->options;
  FrameRegistration r;
  r.W_T_S = W_T_S;
  if (!p_->target) {
    r.reason = "no static reference recorded";
    return r;
  }
  // The shell reaches as far as the largest correction allowed, so that points the believed pose
  // puts outside it still pair.
  const std::vector<Eigen::Vector3d> points =
      pose_detail::shell_points(frame, W_T_S, p_->area, options.margin + options.max_translation, options);
  r.points = points.size();
  if (points.size() < options.min_points) {
    r.reason = fmt::format("static part barely seen ({} points, {} needed)", points.size(), options.min_points);
    return r;
  }
  const Eigen::Isometry3d L_T_S = W_T_L(p_->area).inverse() * W_T_S;
  const pose_detail::LocalPrior prior = frame_prior(L_T_S, W_T_S, mount ? *mount : unknown_mount(options), options);
  const pose_detail::StaticFit fit = pose_detail::fit_static(*p_->target, points, options, prior);
  r.fitness = fit.fitness;
  r.rmse = fit.rmse;
  r.fixed_directions = fit.fixed_directions;
  r.translation = (fit.correction * prior.sensor - prior.sensor).norm();
  r.rotation_deg = Eigen::AngleAxisd(fit.correction.linear()).angle() * 180.0 / std::numbers::pi;
  r.mount_correction = L_T_S.inverse() * fit.correction * L_T_S;
  const Information6d J_inv = pose_detail::adjoint(L_T_S.inverse()).inverse();  // xi_L = J_inv xi_S
  r.information = J_inv.transpose() * fit.information * J_inv;
  if (!fit.within_bounds) {
    r.reason = fmt::format("correction of {:.3f} m, {:.2f} deg is beyond the bounds ({} m, {} deg)", r.translation,
                           r.rotation_deg, options.max_translation, options.max_rotation_deg);
    return r;
  }
  if (fit.fitness < options.min_fitness) {
    r.reason = fmt::format("static part fits {:.0f} % of its points, {:.0f} % needed", 100 * fit.fitness,
                           100 * options.min_fitness);
    return r;
  }
  const Eigen::Isometry3d W_L = W_T_L(p_->area);
  r.correction = W_L * fit.correction * W_L.inverse();
  r.W_T_S = r.correction * W_T_S;
  r.applied = true;
  return r;
}

MountBiasEstimator::MountBiasEstimator(const RegistrationOptions& options, double memory, std::size_t settle)
    : options_(options), keep_(memory > 1.0 ? 1.0 - 1.0 / memory : 0.0), settle_(settle) {
  pose_detail::check_options(options);
}

bool MountBiasEstimator::add(const FrameRegistration& r, const Eigen::Isometry3d& W_T_S_believed) {
  if (!r.applied) return false;
  // What this frame measured of the mount: its correction, as sure as its points were in each
  // direction (a little floor under it, so that it inverts), blurred by the localisation error.
  const Information6d floor = diagonal(10.0, 0.5).inverse();
  const Information6d covariance = (r.information + floor).inverse() + localisation_covariance(W_T_S_believed, options_);
  const Eigen::Matrix<double, 6, 1> xi = pose_detail::twist_of(r.mount_correction);
  if (frames_ >= settle_) {
    const MountPrior now = prior();
    const Eigen::Matrix<double, 6, 1> d = xi - pose_detail::twist_of(now.mount);
    const Information6d S = covariance + now.information.inverse();
    if (d.dot(S.ldlt().solve(d)) > 22.46) return false;  // chi-square, 6 dof, p = 0.001
  }
  const Information6d information = covariance.inverse();
  information_ = keep_ * information_ + information;
  weighted_ = keep_ * weighted_ + information * xi;
  ++frames_;
  return true;
}

MountPrior MountBiasEstimator::prior() const {
  MountPrior p;
  p.information = information_ + mount_information(options_);
  p.mount = pose_detail::motion_of(p.information.ldlt().solve(weighted_));
  p.frames = frames_;
  return p;
}

Eigen::Isometry3d mean_motion(const std::vector<Eigen::Isometry3d>& motions) {
  pose_detail::Twist sum = pose_detail::Twist::Zero();
  for (const Eigen::Isometry3d& m : motions) sum += pose_detail::twist_of(m);
  return motions.empty() ? Eigen::Isometry3d::Identity()
                         : pose_detail::motion_of(sum / static_cast<double>(motions.size()));
}

FrameRegistration register_frame(const FrameView& frame, const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                 const StaticReference& reference, const RegistrationOptions& options) {
  return StaticRegistration(area, reference, options).register_frame(frame, W_T_S, nullptr);
}

}  // namespace cbostm
