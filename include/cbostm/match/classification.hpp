#pragma once
// What matching one object's area against its templates gives.
#include <cbostm/core/signature.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <string>

namespace cbostm {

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
};

}  // namespace cbostm
