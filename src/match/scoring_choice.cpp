#include "match/scoring_choice.hpp"

#include <cbostm/match/classifier.hpp>

#include "match/known_cells.hpp"
#include "match/voxel_weights.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace cbostm {
namespace {

constexpr std::array<Scoring, 3> kCandidates{Scoring::agreement, Scoring::jaccard, Scoring::discriminative};

// Of `usable`, how many are labelled right by their best-scoring other template under `scoring`.
std::size_t leave_one_out_right(const ObjectSpec& object, const std::vector<const Template*>& usable,
                                Scoring scoring) {
  const bool by_sight = detail::matches_by_sight(object, usable);
  // The discriminative weights are learnt without the held-out template, as they would be without
  // its frame: its bits come out of its label's counts.
  const detail::LabelOccupancy all =
      scoring == Scoring::discriminative ? detail::count_label_occupancy(object, usable) : detail::LabelOccupancy{};
  std::size_t right = 0;
  for (const Template* held_out : usable) {
    VoxelWeights weights;
    if (scoring == Scoring::discriminative) {
      detail::LabelOccupancy without = all;
      const auto l = static_cast<std::size_t>(
          std::find(object.labels.begin(), object.labels.end(), held_out->label) - object.labels.begin());
      --without.templates[l];
      for (std::size_t i = 0; i < held_out->bits.size(); ++i)
        if (held_out->bits.test(i)) without.occupied[l][i] -= 1.0;
      weights = detail::weights_from_occupancy(without);
    }
    const std::optional<Signature> known = by_sight ? detail::template_known(*held_out) : std::nullopt;
    const Template* best = nullptr;
    double best_score = -1.0;
    for (const Template* t : usable) {
      if (t == held_out) continue;
      const double s = match_score(held_out->bits, t->bits, scoring, weights.empty() ? nullptr : &weights,
                                   known ? &*known : nullptr);
      if (s > best_score) {
        best_score = s;
        best = t;
      }
    }
    right += best && best->label == held_out->label;
  }
  return right;
}

}  // namespace

std::size_t scoring_switch_margin(std::size_t templates) {
  return std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(0.05 * static_cast<double>(templates))));
}

std::string ScoringChoice::summary() const {
  if (templates == 0) return fmt::format("{} (too few labels with templates to compare)", to_string(scoring));
  const std::size_t chosen = static_cast<std::size_t>(
      std::find(kCandidates.begin(), kCandidates.end(), scoring) - kCandidates.begin());
  if (scoring == Scoring::agreement)
    return fmt::format("agreement (leave-one-out {} of {} right; jaccard {}, discriminative {})", right[0], templates,
                       right[1], right[2]);
  return fmt::format("{} (leave-one-out {} of {} right, agreement {})", to_string(scoring), right[chosen], templates,
                     right[0]);
}

ScoringChoice choose_scoring(const ObjectSpec& object, const std::vector<const Template*>& templates) {
  ScoringChoice c;
  std::vector<const Template*> usable;
  std::vector<std::string> labels;
  for (const Template* t : templates) {
    if (!object.has_label(t->label) || t->bits.size() != object.grid.cells()) continue;
    usable.push_back(t);
    if (std::find(labels.begin(), labels.end(), t->label) == labels.end()) labels.push_back(t->label);
  }
  if (labels.size() < 2) return c;
  c.templates = usable.size();
  for (std::size_t i = 0; i < kCandidates.size(); ++i) c.right[i] = leave_one_out_right(object, usable, kCandidates[i]);
  const std::size_t alternative = c.right[2] > c.right[1] ? 2 : 1;
  if (c.right[alternative] >= c.right[0] + scoring_switch_margin(c.templates)) c.scoring = kCandidates[alternative];
  return c;
}

}  // namespace cbostm
