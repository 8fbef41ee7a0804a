#pragma once
// Registering a frame to the static surroundings of an area before the crop (issue 16): the
// wall, floor, frame and jambs around an object do not change with its state, so aligning the
// frame's points there to a reference recorded with the templates corrects the sensor pose the
// robot believes (its mount bias, its localisation error) to the one the templates were recorded
// in. Templates from one robot then serve another.
//
//   StaticReference ref = build_static_reference(area, train_frames);       // once, with the templates
//   FrameRegistration r = register_frame(frame, W_T_S, area, ref);          // per frame
//   classify(frame, r.W_T_S);                                               // believed pose if !r.applied
//
// The shell: the area's box grown by `margin` on every side. Inside the area only what stays in
// nearly every recorded frame counts (the jambs, the wall behind; not the leaf or the extinguisher);
// outside it, what stays in most (not a box left by for a while). The fit is a robust
// point-to-plane ICP solved about the area's centre with a prior on the correction (docs/registration.md).
#include <cbostm/core/area.hpp>
#include <cbostm/core/frame_view.hpp>

#include <Eigen/Geometry>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace cbostm {

// The builder, the registration and the estimator throw cbostm::Error for options that cannot work.
struct RegistrationOptions {
  double margin = 0.5;             // [m] the shell reaches this far around the area
  double gap = -1.0;               // [m] kept clear around the area; < 0: the area's static voxels count too
  double voxel = 0.03;             // [m] points are thinned to one per voxel
  int pixel_stride = 1;            // an organised frame is read every this many rows and columns
  double max_translation = 0.15;   // [m] largest correction of the sensor's position accepted
  double max_rotation_deg = 5.0;   // largest correction accepted
  double max_correspondence = 0.25;  // [m] a point farther from the reference is no pair, at first
  double final_correspondence = 0.04;  // [m] ... and at the end (the distance shrinks over the iterations)
  double inlier = 0.03;            // [m] a point this close to the reference counts for fitness
  double min_fitness = 0.6;        // share of the shell's points near the reference after the fit
  std::size_t min_points = 150;    // shell points (after thinning) needed to try
  int iterations = 25;
  // How far a robot's mount may be off before any of its frames is seen, as standard deviations
  // in the sensor frame: the prior of a first frame. Directions the static part does not pin down
  // stay near the prior (the believed pose, or a MountPrior's estimate).
  double prior_rotation_deg = 2.0;
  double prior_translation = 0.05;  // [m]
  // How far a robot's base pose strays from frame to frame once its mount error is known (its
  // localisation: x, y and yaw on the floor), and a little slack on every axis.
  double localisation_yaw_deg = 1.5;
  double localisation_xy = 0.03;  // [m]
  double slack_rotation_deg = 0.2;
  double slack_translation = 0.005;  // [m]
  // A point's error on its plane [m], and how many neighbouring points share it (they are not
  // independent): together they weigh the points against the prior.
  double point_sigma = 0.01;
  double point_correlation = 10.0;
  // Reference: a voxel is static when it holds points in at least this share of the frames.
  double static_share = 0.6;
  // Inside the area (gap < 0 keeps its points): a voxel is static when it holds points in this share.
  double inside_static_share = 0.9;
};

// The static surroundings of one area, in the world frame as the recording frames saw it.
struct StaticReference {
  std::vector<Eigen::Vector3f> points;   // W, one per voxel
  std::vector<Eigen::Vector3f> normals;  // W, unit
  std::size_t frames = 0;                // frames it was built from
  [[nodiscard]] bool empty() const { return points.empty(); }
};

// Builds the reference of one area from the frames it is given (e.g. the train frames of every
// label of one object), keeping only their shell points. build(): those points aligned to one
// another, the voxels kept that hold points in static_share of the frames, and the whole moved so
// that the mean correction of its frames is none: it sits where those frames believed they were,
// on average. `corrections`, if given, gets each added frame's correction
// (W_T_S_aligned = corrections[i] * W_T_S; identity for a frame that could not be aligned). An
// empty reference where the frames show too little.
class StaticReferenceBuilder {
 public:
  explicit StaticReferenceBuilder(const AreaBox& area, const RegistrationOptions& options = {});
  void add(const FrameView& frame, const Eigen::Isometry3d& W_T_S);
  [[nodiscard]] std::size_t frames() const { return shells_.size(); }
  [[nodiscard]] StaticReference build(std::vector<Eigen::Isometry3d>* corrections = nullptr) const;

 private:
  AreaBox area_;
  RegistrationOptions options_;
  std::vector<std::vector<Eigen::Vector3d>> shells_;  // per frame, about the area's centre
  std::vector<Eigen::Isometry3d> poses_;              // per frame, the believed W_T_S
};

using Information6d = Eigen::Matrix<double, 6, 6>;  // over (rotation [rad], translation [m])

// What a robot's earlier frames say of its sensor's error (MountBiasEstimator): the correction of
// its pose in the sensor frame, W_T_S_corrected = W_T_S * mount, and how sure, as information.
struct MountPrior {
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  Information6d information = Information6d::Zero();
  std::size_t frames = 0;
};

struct FrameRegistration {
  bool applied = false;  // W_T_S is corrected; otherwise it is the believed one and `reason` says why
  Eigen::Isometry3d W_T_S = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();  // W_T_S = correction * believed
  // The same in the sensor frame (W_T_S = believed * mount_correction), and what the points told
  // of it (information in S): a robot's mount error is estimated from these.
  Eigen::Isometry3d mount_correction = Eigen::Isometry3d::Identity();
  Information6d information = Information6d::Zero();
  double translation = 0.0;    // [m] the sensor moved
  double rotation_deg = 0.0;
  double fitness = 0.0;        // share of the shell's points within `inlier` of the reference
  double rmse = 0.0;           // [m] of those points
  std::size_t points = 0;      // shell points used
  int fixed_directions = 0;    // of the 6, how many the points fixed better than the prior did
  std::string reason;          // empty when applied
};

// A reference prepared for registering many frames (its lookup grid is built once).
class StaticRegistration {
 public:
  StaticRegistration(const AreaBox& area, StaticReference reference, const RegistrationOptions& options = {});
  ~StaticRegistration();
  StaticRegistration(StaticRegistration&&) noexcept;
  StaticRegistration& operator=(StaticRegistration&&) noexcept;

  // Aligns the frame's shell points, seen from W_T_S, to the reference; with `mount`, what the
  // robot's earlier frames say of its error stands where this frame's static part says little.
  // Safe from several threads.
  [[nodiscard]] FrameRegistration register_frame(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                                 const MountPrior* mount = nullptr) const;
  [[nodiscard]] const StaticReference& reference() const;
  [[nodiscard]] const AreaBox& area() const;

 private:
  struct Prepared;
  std::unique_ptr<Prepared> p_;
};

// A robot's mount error, from the corrections of its frames: each frame's correction counts in the
// directions its static part fixed, with the localisation's own frame-to-frame error allowed for;
// older frames fade (`memory` frames) so that a mount that moves is followed; a frame far off the
// estimate (chi-square, 6 dof, 0.999) once `settle` frames are in is left out.
class MountBiasEstimator {
 public:
  explicit MountBiasEstimator(const RegistrationOptions& options = {}, double memory = 50.0, std::size_t settle = 5);
  // False when the frame was not corrected or was left out as an outlier.
  bool add(const FrameRegistration& r, const Eigen::Isometry3d& W_T_S_believed);
  // The estimate so far (no frames: identity with no information).
  [[nodiscard]] MountPrior prior() const;
  [[nodiscard]] std::size_t frames() const { return frames_; }

 private:
  RegistrationOptions options_;
  double keep_;  // per frame
  std::size_t settle_;
  Information6d information_ = Information6d::Zero();
  Eigen::Matrix<double, 6, 1> weighted_ = Eigen::Matrix<double, 6, 1>::Zero();
  std::size_t frames_ = 0;
};

// The mean of small rigid motions (their rotation vectors and translations averaged): where a set
// of corrections sits on average. Identity for none.
[[nodiscard]] Eigen::Isometry3d mean_motion(const std::vector<Eigen::Isometry3d>& motions);

// The same for one frame (prepares the reference each call).
[[nodiscard]] FrameRegistration register_frame(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                               const AreaBox& area, const StaticReference& reference,
                                               const RegistrationOptions& options = {});

}  // namespace cbostm
