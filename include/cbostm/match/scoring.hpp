#pragma once
// How a signature scores against a template (docs/method.md#scores).
#include <cbostm/core/signature.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include <vector>

namespace cbostm {

// Per-voxel weights for Scoring::discriminative, learnt from an object's templates: the variance
// across labels of each voxel's occupancy rate (plus a small floor), so cells that look the same
// in every state (the wall, the empty air) barely count and the cells that tell states apart do.
using VoxelWeights = std::vector<float>;
[[nodiscard]] VoxelWeights learn_voxel_weights(const ObjectSpec& object, const std::vector<const Template*>& templates);

// Score of signature `s` against template bits `t` (same size) under `scoring`, in [0, 1].
// Scoring::discriminative needs `weights` (one per bit); without them it is the agreement score, as
// is Scoring::automatic (ObjectMatcher resolves it first). With `known` (same size), only the cells
// set in it count: the cells the frame could tell about (known_cells); the others are left out of
// both sides of every ratio.
[[nodiscard]] double match_score(const Signature& s, const Signature& t, Scoring scoring,
                                 const VoxelWeights* weights = nullptr, const Signature* known = nullptr);

}  // namespace cbostm
