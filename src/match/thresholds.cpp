// The `auto` reject threshold: leave-one-out matches of an object's templates among themselves.
#include <cbostm/match/rejection.hpp>

#include "match/known_cells.hpp"
#include "match/leave_one_out.hpp"

#include <cbostm/core/occupancy.hpp>
#include <cbostm/match/ranking.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace cbostm {
namespace {

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Agreement counts every cell, so one voxel is 1/N of it; Jaccard counts the occupied ones only, so
// one voxel of a template with k occupied is about 1/k (a sparse window frame: 1/60, not 1/350).
double one_voxel_of_score(const ObjectSpec& object, const std::vector<const Template*>& templates) {
  double all = 1.0 / static_cast<double>(std::max<std::size_t>(object.grid.cells(), 1));
  if (object.scoring != Scoring::jaccard && detail::matches_by_sight(object, templates)) {
    // Matched by sight, a score counts the known cells only: one is 1/k of it, k the templates' median.
    std::vector<double> known;
    for (const Template* t : templates) known.push_back(static_cast<double>(detail::template_known(*t)->count()));
    all = std::max(all, 1.0 / std::max(median_of(known), 1.0));
  }
  if (object.scoring != Scoring::jaccard || templates.empty()) return all;
  std::vector<double> occupied;
  for (const Template* t : templates) occupied.push_back(static_cast<double>(t->bits.count()));
  return std::max(all, 1.0 / std::max(median_of(occupied), 1.0));
}

// The shift search scores frames at their best placement; the templates are then matched among
// themselves the same way, so that the `auto` threshold and the frames' scores are alike. That needs
// every template to carry its shifted reads (recorded with the shift search on).
bool matched_shifted(const ObjectSpec& object, const std::vector<const Template*>& templates) {
  const std::size_t n = search_shifts().size() - 1;
  return object.shift_search && !templates.empty() &&
         std::all_of(templates.begin(), templates.end(), [&](const Template* t) { return t->shifted.size() == n; });
}

}  // namespace

namespace detail {

namespace {

// Template t against u, as a frame recorded as t would score against u.
double template_score(const Template& t, const Template& u, const ObjectSpec& object, const VoxelWeights* weights,
                      const SelfMatch& how) {
  // t's cells known at zero shift stand for its shifted reads too: half a cell moves them little.
  const std::optional<Signature> known = how.by_sight ? template_known(t) : std::nullopt;
  const Signature* mask = known ? &*known : nullptr;
  double best = match_score(t.bits, u.bits, object.scoring, weights, mask);
  if (!how.shifted) return best;
  const auto& shifts = search_shifts();
  for (std::size_t i = 0; i < t.shifted.size(); ++i)
    best = std::max(best, match_score(t.shifted[i], u.bits, object.scoring, weights, mask) -
                              how.per_half_cell * shifts[i + 1].cwiseAbs().sum());
  return best;
}

}  // namespace

SelfMatch self_match(const ObjectSpec& object, const std::vector<const Template*>& templates) {
  const double one_cell = one_voxel_of_score(object, templates);
  return {matched_shifted(object, templates), matches_by_sight(object, templates), kShiftPenaltyVoxels * one_cell,
          one_cell};
}

LeaveOneOut same_label_leave_one_out(const ObjectSpec& object, const std::vector<const Template*>& templates,
                                     const VoxelWeights* weights, const SelfMatch& how) {
  LeaveOneOut r;
  for (const Template* t : templates) {
    double best = -1.0;
    for (const Template* u : templates)
      if (u != t && u->label == t->label) best = std::max(best, template_score(*t, *u, object, weights, how));
    if (best < 0.0) continue;
    r.scores.push_back(std::max(best, 0.0));
    r.of.push_back(t);
  }
  if (r.scores.empty()) return r;
  // The floor of one voxel lets identical templates still leave room for a frame one cell off.
  r.median = median_of(r.scores);
  std::vector<double> dev;
  for (double v : r.scores) dev.push_back(std::abs(v - r.median));
  r.one_cell = how.one_cell;
  r.sigma = std::max(1.4826 * median_of(dev), r.one_cell);
  return r;
}

// The threshold below the leave-one-out scores (docs/method.md#rejection); nullopt without any.
// `sigma_cells`: the least spread allowed, in cells.
std::optional<double> threshold_below(const LeaveOneOut& loo, double sigma_cells) {
  if (loo.scores.empty()) return std::nullopt;
  const double lowest = *std::min_element(loo.scores.begin(), loo.scores.end());
  const double sigma = std::max(loo.sigma, sigma_cells * loo.one_cell);
  return std::clamp(std::min(lowest - loo.one_cell, loo.median - 4.0 * sigma), 0.0, 1.0);
}

// The warning of auto_threshold_outlier, from scores already computed.
std::optional<std::string> outlier_warning(const LeaveOneOut& loo, const ObjectSpec& object, double sigma_cells) {
  if (loo.scores.empty()) return std::nullopt;
  const auto lowest = static_cast<std::size_t>(std::min_element(loo.scores.begin(), loo.scores.end()) - loo.scores.begin());
  if (loo.scores[lowest] >= loo.median - 10.0 * std::max(loo.sigma, sigma_cells * loo.one_cell)) return std::nullopt;
  const Template& t = *loo.of[lowest];
  const std::string name = t.file.empty() ? (t.source.empty() ? t.label : t.source) : t.file.string();
  return fmt::format("{}: this '{}' template matches the other '{}' templates at {:.3f} at best (the median template: "
                     "{:.3f}), and so sets the auto reject threshold of {} to {:.3f}: if something was in the way or "
                     "the robot was badly localised, re-record it",
                     name, t.label, t.label, loo.scores[lowest], loo.median, object.id,
                     *threshold_below(loo, sigma_cells));
}

}  // namespace detail

using detail::same_label_leave_one_out;
using detail::self_match;

std::optional<double> auto_reject_threshold(const ObjectSpec& object, const std::vector<const Template*>& templates,
                                            const VoxelWeights* weights) {
  return detail::threshold_below(same_label_leave_one_out(object, templates, weights, self_match(object, templates)));
}

std::optional<std::string> auto_threshold_outlier(const ObjectSpec& object, const std::vector<const Template*>& templates,
                                                  const VoxelWeights* weights) {
  return detail::outlier_warning(same_label_leave_one_out(object, templates, weights, self_match(object, templates)), object);
}

LabelThresholds same_threshold(const ObjectSpec& object, double reject_threshold) {
  return LabelThresholds(object.labels.size(), reject_threshold);
}

}  // namespace cbostm
