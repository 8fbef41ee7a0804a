// Everything one object needs to be classified, worked out once from its templates.
#include <cbostm/match/object_matcher.hpp>

#include "match/leave_one_out.hpp"
#include "match/ranking_detail.hpp"
#include "match/scoring_choice.hpp"

#include <cbostm/core/occupancy.hpp>

#include <algorithm>

namespace cbostm {

ObjectMatcher::ObjectMatcher(const ObjectSpec& object, std::vector<const Template*> templates)
    : object_(object), templates_(std::move(templates)) {
  if (object_.scoring == Scoring::automatic) {
    const ScoringChoice choice = choose_scoring(object_, templates_);
    choice_ = choice.summary();
    object_.scoring = choice.scoring;
  }
  if (object_.scoring == Scoring::discriminative) weights_ = learn_voxel_weights(object_, templates_);
  const VoxelWeights* w = weights_.empty() ? nullptr : &weights_;
  const RejectRule& rule = object_.reject_below;
  const detail::SelfMatch how = detail::self_match(object_, templates_);
  thresholds_shifted_ = how.shifted;
  shift_penalty_ = how.per_half_cell;
  // One leave-one-out pass over `among` gives both an `auto` threshold and the warning about it.
  const auto automatic = [&](const std::vector<const Template*>& among, double sigma_cells) {
    const detail::LeaveOneOut loo = detail::same_label_leave_one_out(object_, among, w, how);
    const auto t = detail::threshold_below(loo, sigma_cells);
    if (!t) auto_unavailable_ = true;
    if (auto warning = detail::outlier_warning(loo, object_, sigma_cells))
      threshold_outlier_ = threshold_outlier_ ? *threshold_outlier_ + "; " + *warning : *warning;
    return t.value_or(0.0);
  };
  thresholds_.assign(object_.labels.size(), 0.0);
  if (rule.kind == RejectRule::Kind::fixed) thresholds_.assign(object_.labels.size(), rule.threshold);
  if (rule.kind == RejectRule::Kind::automatic) thresholds_.assign(object_.labels.size(), automatic(templates_, 1.0));
  for (const RejectRule::PerLabel& p : rule.per_label) {
    const auto l = static_cast<std::size_t>(std::find(object_.labels.begin(), object_.labels.end(), p.label) -
                                            object_.labels.begin());
    if (l == object_.labels.size()) continue;  // the site parser allows listed labels only
    if (p.kind == RejectRule::Kind::fixed) {
      thresholds_[l] = p.threshold;
      continue;
    }
    std::vector<const Template*> own;
    for (const Template* t : templates_)
      if (t->label == p.label) own.push_back(t);
    thresholds_[l] = automatic(own, detail::kOwnLabelSigmaCells);
  }
}

Classification ObjectMatcher::classify(const Signature& signature, std::size_t points) const {
  return classify_signature(signature, points, object_, templates_, thresholds_, weights_.empty() ? nullptr : &weights_);
}

Classification ObjectMatcher::classify(const HalfCellOccupancy& half) const {
  const AreaOccupancy zero = shifted_occupancy(half, Eigen::Vector3i::Zero());
  return detail::classify_shifted_as(shifted_signatures(half, object_.min_points), zero.points_in_area, object_, templates_,
                             thresholds_, weights_.empty() ? nullptr : &weights_, thresholds_shifted_, shift_penalty_);
}

Classification ObjectMatcher::classify(const FrameView& frame, const Eigen::Isometry3d& W_T_S) const {
  if (object_.shift_search) return classify(count_half_cell_occupancy(frame, W_T_S, object_.area, object_.grid));
  const AreaOccupancy occ = count_area_occupancy(frame, W_T_S, object_.area, object_.grid);
  return classify(signature_from_counts(occ.counts, object_.min_points), occ.points_in_area);
}

}  // namespace cbostm
