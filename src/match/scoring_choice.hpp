#pragma once
// `score: auto`: which of the scores suits an object, decided from its templates alone.
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace cbostm {

struct ScoringChoice {
  Scoring scoring = Scoring::agreement;
  // Leave-one-out: of the templates, how many the other templates label right under each score
  // (agreement, jaccard, discriminative), out of `templates`.
  std::array<std::size_t, 3> right{};
  std::size_t templates = 0;
  // e.g. "jaccard (leave-one-out 16 of 20 right, agreement 14)"
  [[nodiscard]] std::string summary() const;
};

// How many more of the templates another score must label right than agreement (the seed's) to be
// taken instead: leave-one-out on a few dozen templates is noisy, and one template is no evidence.
[[nodiscard]] std::size_t scoring_switch_margin(std::size_t templates);

// Each template of a label of `object` is labelled by its best-scoring other template, under each
// score (discriminative with voxel weights learnt without it). Agreement stays unless jaccard or
// discriminative gets at least scoring_switch_margin() more right; between those two, the one with
// more right, jaccard on a tie. Fewer than two labels with templates: agreement, nothing counted.
[[nodiscard]] ScoringChoice choose_scoring(const ObjectSpec& object, const std::vector<const Template*>& templates);

}  // namespace cbostm
