#pragma once
// When a best match counts as none of the known shapes (docs/method.md#rejection).
#include <cbostm/match/scoring.hpp>

#include <optional>
#include <string>
#include <vector>

namespace cbostm {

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

}  // namespace cbostm
