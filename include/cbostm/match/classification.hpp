#pragma once
// What matching one object's area against its templates gives.
#include <cbostm/core/signature.hpp>
#include <cbostm/core/visibility.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <optional>
#include <string>

namespace cbostm {

// What the frame saw of the area, against what the templates saw (docs/method.md#visibility).
struct AreaVisibility {
  std::size_t expected = 0;   // cells every template saw (or nearly every: 90 %)
  double seen_share = 0.0;    // of those, the share this frame saw too: the confidence of the match
  double hidden_share = 0.0;  // the share hidden: something in front, or no return where the templates had one
  double out_of_view_share = 0.0;  // the rest: outside the image, or behind the area's own contents
  // [m] optical depth of what stands in front of the hidden cells (median), and how far in front of
  // them; NaN where none was in front (the pixels returned nothing).
  double blocker_depth = std::numeric_limits<double>::quiet_NaN();
  double blocker_gap = std::numeric_limits<double>::quiet_NaN();
  bool obstructed = false;  // hidden_share > the object's obstruction_limit(): the label says so
  CellSight sight;          // each cell at zero shift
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
  Signature known;  // the cells that were compared at `shift` (empty: all)
  // Where the frame and the templates could tell (an organised frame, templates with sight, the
  // object's `visibility` on); nullopt otherwise.
  std::optional<AreaVisibility> visibility;
};

}  // namespace cbostm
