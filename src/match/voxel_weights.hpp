#pragma once
// The discriminative score's per-voxel weights from per-label occupancy counts, shared by
// learn_voxel_weights and score: auto's leave-one-out (which takes one template out of the counts
// instead of counting all the others again).
#include <cbostm/match/classifier.hpp>

#include <cstddef>
#include <vector>

namespace cbostm::detail {

struct LabelOccupancy {
  std::vector<std::vector<double>> occupied;  // [label][voxel]: templates of the label with the voxel set
  std::vector<std::size_t> templates;         // [label]
};

// Over the templates of `object` with one of its labels and its grid.
[[nodiscard]] LabelOccupancy count_label_occupancy(const ObjectSpec& object, const std::vector<const Template*>& templates);

// The variance across labels (with templates) of each voxel's occupancy rate, plus a floor of 0.02;
// all floor when fewer than two labels have templates.
[[nodiscard]] VoxelWeights weights_from_occupancy(const LabelOccupancy& counts);

}  // namespace cbostm::detail
