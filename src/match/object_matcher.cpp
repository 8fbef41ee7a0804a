// Everything one object needs to be classified, worked out once from its templates.
#include <cbostm/match/object_matcher.hpp>

#include "match/known_cells.hpp"
#include "match/leave_one_out.hpp"
#include "match/ranking_detail.hpp"
#include "match/scoring_choice.hpp"

#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/projection.hpp>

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
  by_sight_ = how.by_sight;
  if (by_sight_) expected_ = detail::expected_seen(templates_, object_.grid.cells());

  // One leave-one-out pass over `among` gives both an `auto` threshold and the warning about it.
  const auto thresholds_for = [&](const detail::SelfMatch& as, bool warn) {
    const auto automatic = [&](const std::vector<const Template*>& among, double sigma_cells) {
      const detail::LeaveOneOut loo = detail::same_label_leave_one_out(object_, among, w, as);
      const auto t = detail::threshold_below(loo, sigma_cells);
      if (!warn) return t.value_or(0.0);
      if (!t) auto_unavailable_ = true;
      if (auto warning = detail::outlier_warning(loo, object_, sigma_cells))
        threshold_outlier_ = threshold_outlier_ ? *threshold_outlier_ + "; " + *warning : *warning;
      return t.value_or(0.0);
    };
    LabelThresholds out(object_.labels.size(), 0.0);
    if (rule.kind == RejectRule::Kind::fixed) out.assign(object_.labels.size(), rule.threshold);
    if (rule.kind == RejectRule::Kind::automatic) out.assign(object_.labels.size(), automatic(templates_, 1.0));
    for (const RejectRule::PerLabel& p : rule.per_label) {
      const auto l = static_cast<std::size_t>(std::find(object_.labels.begin(), object_.labels.end(), p.label) -
                                              object_.labels.begin());
      if (l == object_.labels.size()) continue;  // the site parser allows listed labels only
      if (p.kind == RejectRule::Kind::fixed) {
        out[l] = p.threshold;
        continue;
      }
      std::vector<const Template*> own;
      for (const Template* t : templates_)
        if (t->label == p.label) own.push_back(t);
      out[l] = automatic(own, detail::kOwnLabelSigmaCells);
    }
    return out;
  };
  thresholds_ = thresholds_for(how, true);
  if (by_sight_) {
    detail::SelfMatch plain = how;
    plain.by_sight = false;
    plain_thresholds_ = thresholds_for(plain, false);
  } else {
    plain_thresholds_ = thresholds_;
  }
}

Classification ObjectMatcher::classify(const Signature& signature, std::size_t points) const {
  return classify_signature(signature, points, object_, templates_, plain_thresholds_,
                            weights_.empty() ? nullptr : &weights_);
}

Classification ObjectMatcher::classify(const HalfCellOccupancy& half) const {
  const AreaOccupancy zero = shifted_occupancy(half, Eigen::Vector3i::Zero());
  return detail::classify_shifted_as(shifted_signatures(half, object_.min_points), zero.points_in_area, object_,
                                     templates_, plain_thresholds_, weights_.empty() ? nullptr : &weights_,
                                     thresholds_shifted_, shift_penalty_);
}

Classification ObjectMatcher::classify(const HalfCellOccupancy& half, const HalfCellSight& sight) const {
  const std::vector<Eigen::Vector3i> only_zero{Eigen::Vector3i::Zero()};
  const std::vector<Eigen::Vector3i>& shifts = object_.shift_search ? search_shifts() : only_zero;
  // The sight at zero shift stands for every placement, as a template's does among the templates:
  // half a cell moves it little, and reading it once costs an eighth of reading it nine times.
  const CellSight seen = cell_sight(sight, Eigen::Vector3i::Zero());
  const AreaOccupancy zero = shifted_occupancy(half, Eigen::Vector3i::Zero());
  std::vector<ShiftedSignature> candidates;
  for (const Eigen::Vector3i& s : shifts) {
    const AreaOccupancy shifted = s.isZero() ? AreaOccupancy{} : shifted_occupancy(half, s);
    ShiftedSignature c{s, signature_from_counts((s.isZero() ? zero : shifted).counts, object_.min_points), {}};
    if (by_sight_) c.known = detail::known_cells(c.signature, seen);
    candidates.push_back(std::move(c));
  }
  Classification c = detail::classify_shifted_as(candidates, zero.points_in_area, object_, templates_,
                                                 by_sight_ ? thresholds_ : plain_thresholds_,
                                                 weights_.empty() ? nullptr : &weights_,
                                                 object_.shift_search && thresholds_shifted_, shift_penalty_);
  if (!by_sight_) return c;

  // What the frame saw of the cells every template saw: the share hidden decides an obstruction,
  // whatever the best match (a blocker wholly outside the area leaves the visible part matching).
  AreaVisibility v;
  v.sight = seen;
  const Signature& occupied = candidates.front().signature;
  v.expected = expected_.count();
  if (v.expected > 0) {
    const auto share = [&](const Signature& s) { return static_cast<double>(s.count()) / static_cast<double>(v.expected); };
    const Signature seen_cells = (occupied | v.sight.visible) & expected_;
    // Hidden by something between the sensor and the area, or returning nothing where every state
    // returned: not by the area's own contents (a moved box hides the floor behind it).
    const Signature hidden = ((v.sight.blocked_from_outside | v.sight.no_return) & expected_).subtract(occupied);
    const Signature occluded = (v.sight.blocked_from_outside & expected_).subtract(occupied);
    v.seen_share = share(seen_cells);
    v.hidden_share = share(hidden);
    v.out_of_view_share = std::max(0.0, 1.0 - v.seen_share - v.hidden_share);
    const Blocker b = blocker_in_front(sight, occluded);
    v.blocker_depth = b.depth;
    v.blocker_gap = b.gap;
    v.obstructed = v.hidden_share > object_.obstruction_limit();
  }
  if (v.obstructed) {  // not accepted, as a score below the threshold is not
    c.rejected = true;
    c.label = object_.has_label("obstructed") ? std::string("obstructed") : object_.on_reject;
  }
  c.visibility = std::move(v);
  return c;
}

AreaReading ObjectMatcher::read(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                const PinholeIntrinsics* K) const {
  AreaReading r;
  const bool see = K && by_sight_;
  if (object_.shift_search || see) {
    r.half = K ? count_half_cell_occupancy(frame, W_T_S, object_.area, object_.grid,
                                           project_half_cell_area(object_.area, object_.grid, W_T_S, *K))
               : count_half_cell_occupancy(frame, W_T_S, object_.area, object_.grid);
    r.occupancy = shifted_occupancy(*r.half, Eigen::Vector3i::Zero());
  } else {
    r.occupancy = K ? count_area_occupancy(frame, W_T_S, object_.area, object_.grid,
                                           project_area(object_.area, W_T_S, *K))
                    : count_area_occupancy(frame, W_T_S, object_.area, object_.grid);
  }
  if (see) r.sight = look_at_half_cells(frame, *K, W_T_S, object_.area, object_.grid);
  return r;
}

Classification ObjectMatcher::classify(const AreaReading& r) const {
  if (r.half && r.sight) return classify(*r.half, *r.sight);
  if (r.half && object_.shift_search) return classify(*r.half);
  return classify(signature_from_counts(r.occupancy.counts, object_.min_points), r.occupancy.points_in_area);
}

Classification ObjectMatcher::classify(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                       const PinholeIntrinsics* K) const {
  return classify(read(frame, W_T_S, K));
}

}  // namespace cbostm
