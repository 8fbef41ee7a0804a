#pragma once
// The complete pose of an object (W_T_O: xyz and roll, pitch, yaw) from its cropped points: a
// coarse search over rotation hypotheses, then robust point-to-plane ICP against the reference.
// Deterministic: the same input gives the same pose. Method and measurements in docs/pose.md.
#include <cbostm/core/area.hpp>
#include <cbostm/pose/pose_estimate.hpp>
#include <cbostm/pose/pose_reference.hpp>
#include <cbostm/match/site.hpp>

#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cbostm {

enum class RotationSearch {
  full,     // orientations spread over all of SO(3), plus yaw turns of the reference's orientation
  yaw,      // turns of the reference's orientation about the world z axis only (upright objects)
  nearby,   // the reference's orientation only (tracking small changes)
};

// A hinged leaf: the pose is searched only as a turn of the closed reference about the hinge.
struct HingeConstraint {
  Hinge hinge;            // world frame, as in the site file
  double min_deg = -5.0;  // searched range of the opening angle
  double max_deg = 95.0;
  double step_deg = 5.0;  // spacing of the starting angles
  // Measure the opening as the angle between the leaf's plane and the wall's (beside and above the
  // leaf, beyond its reach) when both are seen: unlike the fit against the site's hinge it does
  // not move with an error in the believed sensor pose (src/pose/hinge_wall_angle.hpp).
  bool angle_from_wall = true;
};

struct PoseOptions {
  double voxel = 0.01;               // [m] the crop is thinned to one point per voxel first
  std::size_t min_points = 50;       // fewer points left after thinning: "no pose"
  std::size_t max_points = 2500;     // more after thinning: an evenly strided subset (bounds the time)
  RotationSearch search = RotationSearch::full;
  int full_hypotheses = 72;          // orientations for RotationSearch::full (before yaw turns)
  double yaw_step_deg = 30.0;        // spacing of the yaw turns
  std::size_t coarse_points = 96;    // points scored per hypothesis in the coarse search
  int coarse_iterations = 6;         // ICP steps per hypothesis before scoring
  int keep = 6;                      // best hypotheses refined fully (distinct up to the reference's symmetries)
  int iterations = 30;               // ICP steps of the refinement (it stops earlier when converged)
  double max_correspondence = 0.10;  // [m] first refinement step; halves down to `inlier_distance`
  double inlier_distance = 0.03;     // [m] a point within it of the reference counts as explained
  double min_fitness = 0.5;          // below it: "no pose"
  // The floor under the object (world z up) is looked for in the bottom of the crop (see
  // src/pose/support_plane.hpp). With this on, of the refined poses those whose lowest point is more
  // than 3 cm off it rank after those resting on it. Off by default: with the view-coverage ranking
  // it only hurt (the box of docs/pose.md, 150 frames: 4 over 5 deg without it, 27 with it), as
  // clutter at the bottom of a crop passes for a floor.
  bool rests_on_support = false;
  // With this or drop_support_plane on, the fitness counts only the points 3 cm or more above the floor.
  // Always drop the floor's points (up to 3 cm above it) before fitting. Off: measured worse for the box
  // (27 of 99 frames over 5 deg against 4 of 50), as it cuts the bottom of the object too. A floor that
  // is more than 30 % of the crop is dropped either way (a believed sensor pose tilts it in).
  bool drop_support_plane = false;
  std::optional<HingeConstraint> hinge;
};

struct PoseResult {
  std::optional<PoseEstimate> pose;  // nullopt = no pose; `reason` says why
  std::string reason;                // empty when there is a pose
  std::size_t points = 0;            // after thinning (and dropping the floor)
  std::size_t support_points = 0;    // dropped as the floor under the object (drop_support_plane)
  double converged_step = 0.0;       // [m] last ICP update of the chosen hypothesis
  // Hinged leaf: the angle was measured against the wall (else by the fit against the hinge, and
  // `wall_reason` says why not).
  bool angle_from_wall = false;
  std::string wall_reason;
  // The equally good poses of a symmetric reference, the reported one first (size 1 if none).
  std::vector<Eigen::Isometry3d> equivalent;
  [[nodiscard]] bool ok() const { return pose.has_value(); }
};

// Prepares a reference once (its nearest-surface lookup) for many estimates; keep one per template.
class PoseEstimator {
 public:
  // Throws cbostm::Error when the reference has fewer than 10 points or bad options.
  explicit PoseEstimator(PoseReference reference, PoseOptions options = {});
  ~PoseEstimator();
  PoseEstimator(PoseEstimator&&) noexcept;
  PoseEstimator& operator=(PoseEstimator&&) noexcept;

  // `world_points`: the object's cropped points (crop_to_area), world frame; NaN points are skipped.
  // `viewpoint`: where the sensor was (W_T_S.translation()); with a reference of outward normals it
  // rules out poses that show the camera the back of a surface (a box matched to its far face).
  // Pass it for solid objects; leave it out for ones built of parts thinner than ~3x the depth noise
  // (chair legs, a 2.5 cm backrest at 3 m), where noise puts points nearer the part's back side.
  // With options.hinge, angle_deg of the estimate is set (0 = the reference's pose).
  // `crop`: the area the points were cropped to. With a viewpoint and outward normals, poses are also
  // ranked by how much of what they would show the camera inside the crop was not seen. With
  // options.hinge the points may reach past it (with_wall_context): the wall is measured on all of
  // them, the leaf is fitted to those inside `crop`.
  [[nodiscard]] PoseResult estimate(const std::vector<Eigen::Vector3f>& world_points,
                                    const std::optional<Eigen::Vector3d>& viewpoint = std::nullopt,
                                    const std::optional<AreaBox>& crop = std::nullopt) const;
  [[nodiscard]] const PoseReference& reference() const;
  [[nodiscard]] const PoseOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What to crop a hinged object's frame to for PoseEstimator::estimate: its area widened by 0.5 m
// each way in x and y. The opening is measured against the wall beside the leaf, and the area holds
// little more of it than the door's frame; pass the area itself as `crop`, the fit keeps to it.
[[nodiscard]] AreaBox with_wall_context(const AreaBox& area);

// One-off: builds a PoseEstimator and runs it (the lookup costs a few ms; reuse one for many frames).
[[nodiscard]] PoseResult estimate_pose(const std::vector<Eigen::Vector3f>& world_points, const PoseReference& reference,
                                       const PoseOptions& options = {},
                                       const std::optional<Eigen::Vector3d>& viewpoint = std::nullopt,
                                       const std::optional<AreaBox>& crop = std::nullopt);

// Opening angle [deg] of a hinged leaf: the turn from W_T_O_closed to W_T_O about hinge.axis
// (positive about the axis, as in the site file), in (-180, 180]. Any tilt off the axis is ignored.
[[nodiscard]] double hinge_angle_deg(const Eigen::Isometry3d& W_T_O, const Eigen::Isometry3d& W_T_O_closed,
                                     const Hinge& hinge);

// How far an estimate is from the truth, for evaluation: position error [m] of the origin and the
// angle of R_est^-1 * R_true [deg], the least over the truth's symmetric equivalents (W_T_O_true * S).
struct PoseError {
  double position_m = 0.0;
  double rotation_deg = 0.0;
};
[[nodiscard]] PoseError pose_error(const Eigen::Isometry3d& W_T_O_est, const Eigen::Isometry3d& W_T_O_true,
                                   const std::vector<Eigen::Isometry3d>& symmetries = {});

}  // namespace cbostm
