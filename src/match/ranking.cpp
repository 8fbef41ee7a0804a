// Ranking an object's labels by their best template: the winner, the runner-up, and rejection.
#include <cbostm/match/ranking.hpp>

#include "match/leave_one_out.hpp"
#include "match/ranking_detail.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/match/rejection.hpp>

#include <fmt/core.h>

#include <algorithm>

namespace cbostm {
namespace {

// Best score per label over the templates, `score(t)` giving a template's score and the candidate
// signature it was reached on; fills everything but `signature` and `shift`, and returns the
// candidate the winning template used.
template <typename ScoreFn>
std::size_t rank_labels(Classification& c, std::size_t bits, const ObjectSpec& object,
                        const std::vector<const Template*>& templates, const LabelThresholds& thresholds,
                        ScoreFn score) {
  c.object_id = object.id;
  c.model = object.model;
  if (thresholds.size() != object.labels.size())
    throw Error(fmt::format("object '{}': {} reject thresholds for {} labels", object.id, thresholds.size(),
                            object.labels.size()));
  if (templates.empty()) throw Error(fmt::format("no templates for object '{}': record some first", object.id));

  // Best score per label; labels in report order make ties deterministic.
  std::vector<double> best(object.labels.size(), -1.0);
  std::vector<std::size_t> used(object.labels.size(), 0);
  for (const Template* t : templates) {
    const auto it = std::find(object.labels.begin(), object.labels.end(), t->label);
    if (it == object.labels.end()) continue;
    if (t->bits.size() != bits)
      throw Error(fmt::format("{}: grid: {} bits, but object '{}' has {}", t->file.string(), t->bits.size(), object.id,
                              bits));
    const auto l = static_cast<std::size_t>(it - object.labels.begin());
    const auto [v, k] = score(*t);
    if (v > best[l]) {
      best[l] = v;
      used[l] = k;
    }
  }
  std::size_t win = best.size();
  std::size_t second = best.size();
  for (std::size_t i = 0; i < best.size(); ++i) {
    if (best[i] < 0.0) continue;
    if (win == best.size() || best[i] > best[win]) {
      second = win;
      win = i;
    } else if (second == best.size() || best[i] > best[second]) {
      second = i;
    }
  }
  if (win == best.size()) throw Error(fmt::format("no usable templates for object '{}'", object.id));
  c.best_match = object.labels[win];
  c.score = best[win];
  if (second != best.size()) {
    c.runner_up = object.labels[second];
    c.runner_up_score = best[second];
  }
  c.threshold = thresholds[win];
  c.rejected = c.score < c.threshold;
  c.label = c.rejected ? object.on_reject : c.best_match;
  return used[win];
}

}  // namespace

Classification classify_signature(const Signature& signature, std::size_t points, const ObjectSpec& object,
                                  const std::vector<const Template*>& templates, double reject_threshold,
                                  const VoxelWeights* weights) {
  return classify_signature(signature, points, object, templates, same_threshold(object, reject_threshold), weights);
}

Classification classify_signature(const Signature& signature, std::size_t points, const ObjectSpec& object,
                                  const std::vector<const Template*>& templates, const LabelThresholds& thresholds,
                                  const VoxelWeights* weights) {
  Classification c;
  c.points = points;
  c.signature = signature;
  rank_labels(c, signature.size(), object, templates, thresholds, [&](const Template& t) {
    return std::pair{match_score(signature, t.bits, object.scoring, weights), std::size_t{0}};
  });
  return c;
}

Classification classify_shifted(const std::vector<ShiftedSignature>& candidates, std::size_t points,
                                const ObjectSpec& object, const std::vector<const Template*>& templates,
                                double reject_threshold, const VoxelWeights* weights) {
  return classify_shifted(candidates, points, object, templates, same_threshold(object, reject_threshold), weights);
}

namespace detail {

const Signature* known_of(const ShiftedSignature& s) { return s.known.size() ? &s.known : nullptr; }

// classify_shifted with how the templates were matched among themselves (self_match) given, so
// that ObjectMatcher works it out once per load rather than per frame.
Classification classify_shifted_as(const std::vector<ShiftedSignature>& candidates, std::size_t points,
                                   const ObjectSpec& object, const std::vector<const Template*>& templates,
                                   const LabelThresholds& thresholds, const VoxelWeights* weights,
                                   bool thresholds_shifted, double per_half_cell) {
  if (candidates.empty()) throw Error(fmt::format("object '{}': no signatures to classify", object.id));
  Classification c;
  c.points = points;
  const std::size_t k = rank_labels(c, candidates.front().signature.size(), object, templates, thresholds,
                                    [&](const Template& t) {
                                      std::pair<double, std::size_t> best{-1.0, 0};
                                      for (std::size_t i = 0; i < candidates.size(); ++i) {
                                        const double v = match_score(candidates[i].signature, t.bits, object.scoring,
                                                                     weights, known_of(candidates[i])) -
                                                          per_half_cell * candidates[i].shift.cwiseAbs().sum();
                                        if (v > best.first) best = {v, i};
                                      }
                                      best.first = std::max(best.first, 0.0);
                                      return best;
                                    });
  c.signature = candidates[k].signature;
  c.shift = candidates[k].shift;
  c.known = candidates[k].known;
  if (thresholds_shifted) {
    // The templates were matched among themselves shifted too, so the threshold is of such scores.
    c.rejected = c.score < c.threshold;
  } else {
    // Templates recorded without their shifted reads: the threshold is of unshifted scores, and the
    // best over nine placements would let an obstruction through. A threshold of the winning label
    // alone is met by that label's templates alone.
    const auto zero = std::find_if(candidates.begin(), candidates.end(),
                                   [](const ShiftedSignature& s) { return s.shift.isZero(); });
    const ShiftedSignature& unshifted = zero != candidates.end() ? *zero : candidates[k];
    const bool own_label = !object.reject_below.per_label.empty();
    double plain = 0.0;
    for (const Template* t : templates)
      if (own_label ? t->label == c.best_match : object.has_label(t->label))
        plain = std::max(plain, match_score(unshifted.signature, t->bits, object.scoring, weights, known_of(unshifted)));
    c.rejected = plain < c.threshold;
  }
  c.label = c.rejected ? object.on_reject : c.best_match;
  return c;
}

}  // namespace detail

Classification classify_shifted(const std::vector<ShiftedSignature>& candidates, std::size_t points,
                                const ObjectSpec& object, const std::vector<const Template*>& templates,
                                const LabelThresholds& thresholds, const VoxelWeights* weights) {
  const detail::SelfMatch how = detail::self_match(object, templates);
  return detail::classify_shifted_as(candidates, points, object, templates, thresholds, weights, how.shifted,
                             how.per_half_cell);
}

}  // namespace cbostm
