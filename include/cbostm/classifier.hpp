#pragma once
// Spatial template matching: the signature of an area against the templates of its object.
#include <cbostm/frame.hpp>
#include <cbostm/occupancy.hpp>
#include <cbostm/scoring_choice.hpp>
#include <cbostm/site.hpp>
#include <cbostm/template_store.hpp>

#include <optional>
#include <string>
#include <vector>

namespace cbostm {

// Where the object is and how it is turned, when a pose estimator ran (see pose issue).
struct PoseEstimate {
  Eigen::Isometry3d W_T_O = Eigen::Isometry3d::Identity();
  double fitness = 0.0;                // share of points explained by the reference, in [0, 1]
  double rmse = 0.0;                   // [m] of the inliers
  std::optional<double> angle_deg;     // opening angle about the hinge, for hinged objects
  // The reference's rigid symmetries in O (W_T_O * S fits as well as W_T_O), for scoring against a truth.
  std::vector<Eigen::Isometry3d> symmetries;
};

struct Classification {
  std::string object_id;
  std::string model;
  std::string label;           // the winner, or the object's on_reject label
  double score = 0.0;          // of the best template, in [0, 1]
  std::string runner_up;       // best label other than the winner's template label; empty if none
  double runner_up_score = 0.0;
  std::string best_match;      // label of the best template (differs from `label` when rejected)
  bool rejected = false;       // best score below the threshold
  double threshold = 0.0;      // the reject threshold in force
  std::size_t points = 0;      // points in the area
  Signature signature;         // at `shift`
  // [half cells] along the area's x, y, z: where the area was read for the best template (shift
  // search); zero without it.
  Eigen::Vector3i shift = Eigen::Vector3i::Zero();
  std::optional<PoseEstimate> pose;
  // `label` comes from the pose's opening angle (the object's hinge.angles), not from the best
  // template, which `best_match` still names.
  bool label_from_angle = false;
};

// Per-voxel weights for Scoring::discriminative, learnt from an object's templates: the variance
// across labels of each voxel's occupancy rate (plus a small floor), so cells that look the same
// in every state (the wall, the empty air) barely count and the cells that tell states apart do.
using VoxelWeights = std::vector<float>;
[[nodiscard]] VoxelWeights learn_voxel_weights(const ObjectSpec& object, const std::vector<const Template*>& templates);

// Score of signature `s` against template bits `t` (same size) under `scoring`, in [0, 1].
// Scoring::discriminative needs `weights` (one per bit); without them it is the agreement score, as
// is Scoring::automatic (ObjectMatcher resolves it first).
[[nodiscard]] double match_score(const Signature& s, const Signature& t, Scoring scoring,
                                 const VoxelWeights* weights = nullptr);

// The `auto` reject threshold from the templates themselves: for each template, its best score
// against the other templates of the same label (leave-one-out), at its best shift when the object
// searches shifts and every template carries its shifted reads; the threshold sits below that
// distribution by a robust margin (docs/method.md). nullopt when no label has two templates.
[[nodiscard]] std::optional<double> auto_reject_threshold(const ObjectSpec& object,
                                                          const std::vector<const Template*>& templates,
                                                          const VoxelWeights* weights = nullptr);
// A warning when the template with the lowest of those scores lies more than 10 sigma below their
// median: alone it sets the `auto` threshold (one template recorded with someone in the way, or
// from a badly localised robot, can switch rejection off), so it names it. nullopt otherwise.
[[nodiscard]] std::optional<std::string> auto_threshold_outlier(const ObjectSpec& object,
                                                                const std::vector<const Template*>& templates,
                                                                const VoxelWeights* weights = nullptr);

// The reject threshold of a best match of each label, in ObjectSpec::labels order; 0 never rejects.
using LabelThresholds = std::vector<double>;
// One threshold for every label of `object`.
[[nodiscard]] LabelThresholds same_threshold(const ObjectSpec& object, double reject_threshold);

// Classifies one object from its signature. `templates` must all belong to `object`.
[[nodiscard]] Classification classify_signature(const Signature& signature, std::size_t points,
                                                const ObjectSpec& object,
                                                const std::vector<const Template*>& templates,
                                                double reject_threshold, const VoxelWeights* weights = nullptr);
[[nodiscard]] Classification classify_signature(const Signature& signature, std::size_t points,
                                                const ObjectSpec& object,
                                                const std::vector<const Template*>& templates,
                                                const LabelThresholds& thresholds,
                                                const VoxelWeights* weights = nullptr);


// What a template's score loses per half cell of shift (L1), in voxels: a shift must explain 5 more
// voxels than the area as it is. A voxel is 1/N of the agreement score but about 1/k of the Jaccard
// score (k occupied cells, the templates' median), so the penalty is in the score's own units.
// Without it a door leaf read half a cell off passes for the next opening angle; 4 to 8 measured
// alike.
inline constexpr double kShiftPenaltyVoxels = 5.0;


// As classify_signature, each template scoring its best over `candidates` (less the shift
// penalty); the result carries the signature and the shift of the winning template's best.
// `candidates` must not be empty. When every template carries its shifted reads
// (Template::shifted), that best score is what the threshold judges, as the `auto` threshold was
// worked out from such scores; otherwise the unshifted signature must reach it (against the winning
// label's templates, with thresholds of one label alone).
[[nodiscard]] Classification classify_shifted(const std::vector<ShiftedSignature>& candidates, std::size_t points,
                                              const ObjectSpec& object, const std::vector<const Template*>& templates,
                                              double reject_threshold, const VoxelWeights* weights = nullptr);
[[nodiscard]] Classification classify_shifted(const std::vector<ShiftedSignature>& candidates, std::size_t points,
                                              const ObjectSpec& object, const std::vector<const Template*>& templates,
                                              const LabelThresholds& thresholds,
                                              const VoxelWeights* weights = nullptr);

// Everything one object needs to be classified, worked out once from its templates: the score
// (`auto` resolved by choose_scoring), the reject threshold in force and, for the discriminative
// score, the voxel weights.
class ObjectMatcher {
 public:
  ObjectMatcher(const ObjectSpec& object, std::vector<const Template*> templates);

  [[nodiscard]] Classification classify(const Signature& signature, std::size_t points) const;
  // With the shift search, from the half-cell counts of the area (whatever the site says).
  [[nodiscard]] Classification classify(const HalfCellOccupancy& half) const;
  // Registers, crops, voxelises and classifies in one go; searches shifts when the object's
  // shift_search is on.
  [[nodiscard]] Classification classify(const Frame& frame, const Eigen::Isometry3d& W_T_S) const;

  // The object as the site gives it, but with `scoring` resolved (never Scoring::automatic).
  [[nodiscard]] const ObjectSpec& object() const { return object_; }
  // How `score: auto` was resolved; nullopt when the site names the score.
  [[nodiscard]] const std::optional<ScoringChoice>& scoring_choice() const { return choice_; }
  [[nodiscard]] const std::vector<const Template*>& templates() const { return templates_; }
  // The reject threshold in force for a best match of each label (ObjectSpec::labels order).
  [[nodiscard]] const LabelThresholds& thresholds() const { return thresholds_; }
  // True when reject_below is auto but no label (or, per label, a listed label) has two templates,
  // so nothing (of it) is rejected.
  [[nodiscard]] bool auto_threshold_unavailable() const { return auto_unavailable_; }
  // See auto_threshold_outlier (reject_below: auto only).
  [[nodiscard]] const std::optional<std::string>& threshold_outlier() const { return threshold_outlier_; }

 private:
  ObjectSpec object_;
  std::optional<ScoringChoice> choice_;
  std::vector<const Template*> templates_;
  VoxelWeights weights_;
  LabelThresholds thresholds_;
  bool thresholds_shifted_ = false;  // worked out from shifted template matches (every template has its reads)
  double shift_penalty_ = 0.0;       // per half cell, in the score's units
  bool auto_unavailable_ = false;
  std::optional<std::string> threshold_outlier_;
};

// The whole per-frame job for a site: each object whose area the frame covers (or just `only`).
// Covered: the area holds at least min_area_points points, or (organised frames) its centre lies
// inside the frame's view cone, so an area hidden by something close to the camera is still
// classified (and rejected as none of the known shapes).
class SiteClassifier {
 public:
  SiteClassifier(const Site& site, TemplateStore& store);

  // Re-reads the store if it changed and recomputes thresholds and weights.
  void refresh();

  [[nodiscard]] std::vector<Classification> classify(const Frame& frame, const Eigen::Isometry3d& W_T_S,
                                                     const std::optional<std::string>& only = std::nullopt);
  [[nodiscard]] Classification classify_object(const Frame& frame, const Eigen::Isometry3d& W_T_S,
                                               const ObjectSpec& object);
  // The object's ObjectMatcher::thresholds(); empty for an unknown object.
  [[nodiscard]] LabelThresholds thresholds(const std::string& object_id) const;
  // The matcher of an object with templates; nullptr for one without (or unknown).
  [[nodiscard]] const ObjectMatcher* matcher(const std::string& object_id) const;

 private:
  const Site& site_;
  TemplateStore& store_;
  std::map<std::string, ObjectMatcher> matchers_;
  bool loaded_ = false;
};

}  // namespace cbostm
