#pragma once
// One object's matching, worked out once from its templates.
#include <cbostm/core/frame_view.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/pinhole.hpp>
#include <cbostm/core/visibility.hpp>
#include <cbostm/match/classification.hpp>
#include <cbostm/match/rejection.hpp>

#include <optional>
#include <string>
#include <vector>

namespace cbostm {

// Everything one object needs to be classified, worked out once from its templates: the score
// (`auto` resolved by choose_scoring), the reject threshold in force and, for the discriminative
// score, the voxel weights.
// What one frame holds of one area, read once: the counts (half cells for the shift search or
// visibility), and what the frame saw of it where it can tell.
struct AreaReading {
  std::optional<HalfCellOccupancy> half;
  AreaOccupancy occupancy;             // at zero shift
  std::optional<HalfCellSight> sight;
};

class ObjectMatcher {
 public:
  ObjectMatcher(const ObjectSpec& object, std::vector<const Template*> templates);

  [[nodiscard]] Classification classify(const Signature& signature, std::size_t points) const;
  // With the shift search, from the half-cell counts of the area (whatever the site says).
  [[nodiscard]] Classification classify(const HalfCellOccupancy& half) const;
  // From the half-cell counts and what the frame saw of them (look_at_half_cells): shifts searched
  // as the site says; where the templates carry their sight too (matches_by_sight()), only the
  // cells the frame could tell about are compared, and an area hidden beyond the object's
  // obstruction_limit() is reported obstructed (Classification::visibility).
  [[nodiscard]] Classification classify(const HalfCellOccupancy& half, const HalfCellSight& sight) const;
  // Registers, crops, voxelises and classifies in one go; searches shifts when the object's
  // shift_search is on. With `K`, the camera of an organised frame, it also looks at what the
  // frame saw of the area (the overload above).
  [[nodiscard]] Classification classify(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                        const PinholeIntrinsics* K = nullptr) const;
  // The two halves of that: read the area (only the pixels it projects to when K is given), then
  // classify what was read.
  [[nodiscard]] AreaReading read(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                 const PinholeIntrinsics* K = nullptr) const;
  [[nodiscard]] Classification classify(const AreaReading& reading) const;

  // Every template carries its sight and the object has visibility on (see classify).
  [[nodiscard]] bool matches_by_sight() const { return by_sight_; }

  // The object as the site gives it, but with `scoring` resolved (never Scoring::automatic).
  [[nodiscard]] const ObjectSpec& object() const { return object_; }
  // How `score: auto` was resolved, e.g. "jaccard (leave-one-out 16 of 20 right, agreement 14)";
  // nullopt when the site names the score.
  [[nodiscard]] const std::optional<std::string>& scoring_choice() const { return choice_; }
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
  std::optional<std::string> choice_;
  std::vector<const Template*> templates_;
  VoxelWeights weights_;
  LabelThresholds thresholds_;        // of scores as the templates are matched (by sight where they can be)
  LabelThresholds plain_thresholds_;  // of scores over every cell, for frames that cannot tell what they saw
  bool by_sight_ = false;
  Signature expected_;  // the cells (nearly) every template saw
  bool thresholds_shifted_ = false;  // worked out from shifted template matches (every template has its reads)
  double shift_penalty_ = 0.0;       // per half cell, in the score's units
  bool auto_unavailable_ = false;
  std::optional<std::string> threshold_outlier_;
};

}  // namespace cbostm
