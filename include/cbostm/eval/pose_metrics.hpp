#pragma once
// Pose errors for evaluation (`cboscan eval`): each test frame whose truth carries a pose or an
// opening angle is scored against the estimate, and the errors are summarised per model by median,
// 95th percentile and maximum. Definitions and the metrics.json schema in docs/metrics.md.
#include <cbostm/eval/pose_truth.hpp>
#include <cbostm/pose/model_symmetries.hpp>
#include <cbostm/pose/pose_estimate.hpp>

#include <Eigen/Geometry>

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace cbostm {


inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// One scored frame. Errors are NaN where the truth or the estimate lacks the quantity.
struct PoseObservation {
  std::string file, object, model;
  bool truth_pose = false;   // the truth has W_T_O
  bool truth_angle = false;  // the truth has an opening angle
  bool estimated = false;    // the estimator gave a pose
  std::string reason;        // why there is no pose (empty when estimated)
  double fitness = kNoValue;
  double angle_deg = kNoValue;        // estimated opening angle
  double position_m = kNoValue;       // |t_est - t_true| of the nearest symmetric equivalent
  double rotation_deg = kNoValue;     // angle of R_est^-1 R_true, least over the symmetries
  double angle_error_deg = kNoValue;  // |angle_est - angle_true| as a turn, in [0, 180]
};

// Scores `estimate` (nullptr = no pose, `reason` says why) against `truth`. `symmetries` are the
// isometries S of O under which the model is unchanged: the truth W_T_O * S counts as well as
// W_T_O (cbostm::pose_error).
[[nodiscard]] PoseObservation score_pose(const PoseTruth& truth, const PoseEstimate* estimate, const std::string& reason,
                                         const std::vector<Eigen::Isometry3d>& symmetries = {});

// Summary of one error over the frames that have it.
struct ErrorStats {
  std::size_t count = 0;
  double median = kNoValue, p95 = kNoValue, max = kNoValue;  // NaN when count == 0
};

// Percentile p (0..100) by linear interpolation between closest ranks: the sorted values x_0..x_{n-1}
// give x at rank h = (n - 1) p / 100, i.e. x_floor(h) + (h - floor(h)) (x_ceil(h) - x_floor(h))
// (numpy's default, Hyndman-Fan type 7). NaN values are skipped; NaN when none is left.
// Throws cbostm::Error for p outside [0, 100].
[[nodiscard]] double percentile(std::vector<double> values, double p);
// count, median (p = 50), p95 and max of the non-NaN values.
[[nodiscard]] ErrorStats error_stats(const std::vector<double>& values);

struct ModelPoseMetrics {
  std::string model;
  std::size_t frames = 0;        // frames whose truth has a pose or an angle
  std::size_t with_pose = 0;     // the estimator gave a pose
  std::size_t without_pose = 0;  // it did not
  // Why not, by the reason's text before its first ':' ("fitness too low", "too few points", ...),
  // most frequent first (then by name).
  std::vector<std::pair<std::string, std::size_t>> reasons;
  ErrorStats position_m, rotation_deg, angle_deg;  // angle_deg: the error |est - truth|
};

// The kind of a no-pose reason: its text before the first ':' (the numbers after it vary).
[[nodiscard]] std::string reason_kind(const std::string& reason);

// Per model, in order of first appearance. Observations whose truth has neither a pose nor an
// angle are not counted.
[[nodiscard]] std::vector<ModelPoseMetrics> compute_pose_metrics(const std::vector<PoseObservation>& observations);

// Plain-text table for a terminal: one row per model (frames, with/without a pose and the reasons,
// median / p95 / max of the position error in cm, the rotation and the angle errors in degrees).
[[nodiscard]] std::string pose_metrics_table(const std::vector<ModelPoseMetrics>& models);

}  // namespace cbostm
