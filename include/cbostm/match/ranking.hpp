#pragma once
// An object's labels ranked by their best template: winner, runner-up, rejection.
#include <cbostm/core/occupancy.hpp>
#include <cbostm/match/classification.hpp>
#include <cbostm/match/rejection.hpp>

#include <vector>

namespace cbostm {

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

}  // namespace cbostm
