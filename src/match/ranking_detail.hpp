#pragma once
// classify_shifted with how the templates were matched among themselves (detail::self_match) given,
// so that ObjectMatcher works it out once per load rather than per frame. Private to matching.
#include <cbostm/match/ranking.hpp>

namespace cbostm::detail {

// The candidate's mask of known cells for match_score, or null where every cell counts.
[[nodiscard]] const Signature* known_of(const ShiftedSignature& s);

[[nodiscard]] Classification classify_shifted_as(const std::vector<ShiftedSignature>& candidates, std::size_t points,
                                                 const ObjectSpec& object, const std::vector<const Template*>& templates,
                                                 const LabelThresholds& thresholds, const VoxelWeights* weights,
                                                 bool thresholds_shifted, double per_half_cell);

}  // namespace cbostm::detail
