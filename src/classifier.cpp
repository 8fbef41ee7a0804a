#include <cbostm/classifier.hpp>

#include <cbostm/error.hpp>
#include <cbostm/occupancy.hpp>

#include "voxel_weights.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <bit>
#include <cmath>

namespace cbostm {
namespace {

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The angular extent of an organised frame, read off its valid points (every 7th, enough for the
// bounds), so that an area hidden behind an obstruction still counts as in view.
struct ViewCone {
  bool known = false;
  float tan_x = 0.0F, tan_y = 0.0F;
  static constexpr double kMaxRange = 10.0;  // [m] beyond every depth camera of this class

  explicit ViewCone(const Frame& f) {
    if (!f.organised()) return;
    for (std::size_t i = 0; i < f.points.size(); i += 7) {
      const Eigen::Vector3f& p = f.points[i];
      if (!(p.z() > 0.0F) || !p.allFinite()) continue;
      tan_x = std::max(tan_x, std::abs(p.x() / p.z()));
      tan_y = std::max(tan_y, std::abs(p.y() / p.z()));
      known = true;
    }
  }
  [[nodiscard]] bool sees(const Eigen::Vector3d& p_S) const {
    return known && p_S.z() > 0.0 && p_S.z() <= kMaxRange && std::abs(p_S.x()) <= tan_x * p_S.z() &&
           std::abs(p_S.y()) <= tan_y * p_S.z();
  }
};

}  // namespace

namespace detail {

LabelOccupancy count_label_occupancy(const ObjectSpec& object, const std::vector<const Template*>& templates) {
  const std::size_t n = object.grid.cells();
  LabelOccupancy c;
  c.occupied.assign(object.labels.size(), std::vector<double>(n, 0.0));
  c.templates.assign(object.labels.size(), 0);
  for (const Template* t : templates) {
    const auto it = std::find(object.labels.begin(), object.labels.end(), t->label);
    if (it == object.labels.end() || t->bits.size() != n) continue;
    const auto l = static_cast<std::size_t>(it - object.labels.begin());
    ++c.templates[l];
    for (std::size_t i = 0; i < n; ++i) c.occupied[l][i] += t->bits.test(i) ? 1.0 : 0.0;
  }
  return c;
}

VoxelWeights weights_from_occupancy(const LabelOccupancy& c) {
  const std::size_t n = c.occupied.empty() ? 0 : c.occupied.front().size();
  // A floor keeps every voxel in play, so a frame unlike every template (an obstruction) still
  // scores low wherever it differs.
  constexpr double kFloor = 0.02;
  VoxelWeights w(n, static_cast<float>(kFloor));
  std::size_t labels = 0;
  for (std::size_t count : c.templates) labels += count > 0;
  if (labels < 2) return w;
  for (std::size_t i = 0; i < n; ++i) {
    double mean = 0.0, sq = 0.0;
    for (std::size_t l = 0; l < c.templates.size(); ++l) {
      if (!c.templates[l]) continue;
      const double r = c.occupied[l][i] / static_cast<double>(c.templates[l]);
      mean += r;
      sq += r * r;
    }
    mean /= static_cast<double>(labels);
    w[i] = static_cast<float>(kFloor + std::max(0.0, sq / static_cast<double>(labels) - mean * mean));
  }
  return w;
}

}  // namespace detail

VoxelWeights learn_voxel_weights(const ObjectSpec& object, const std::vector<const Template*>& templates) {
  return detail::weights_from_occupancy(detail::count_label_occupancy(object, templates));
}

double match_score(const Signature& s, const Signature& t, Scoring scoring, const VoxelWeights* weights) {
  if (s.size() != t.size() || s.size() == 0) return 0.0;
  if (scoring == Scoring::jaccard) {
    const std::size_t u = union_bits(s, t);
    return u == 0 ? 1.0 : static_cast<double>(common_bits(s, t)) / static_cast<double>(u);
  }
  if (scoring == Scoring::discriminative && weights && weights->size() == s.size()) {
    // Visit only the differing bits: there are few of them when it matters.
    double total = 0.0;
    for (float w : *weights) total += w;
    double differ = 0.0;
    const auto& ws = s.words();
    const auto& wt = t.words();
    for (std::size_t k = 0; k < ws.size(); ++k)
      for (std::uint64_t x = ws[k] ^ wt[k]; x; x &= x - 1)
        differ += (*weights)[k * 64 + static_cast<std::size_t>(std::countr_zero(x))];
    return total > 0.0 ? 1.0 - differ / total : 1.0;
  }
  return static_cast<double>(agreeing_bits(s, t)) / static_cast<double>(s.size());
}

namespace {

// Agreement counts every cell, so one voxel is 1/N of it; Jaccard counts the occupied ones only, so
// one voxel of a template with k occupied is about 1/k (a sparse window frame: 1/60, not 1/350).
double one_voxel_of_score(const ObjectSpec& object, const std::vector<const Template*>& templates) {
  const double all = 1.0 / static_cast<double>(std::max<std::size_t>(object.grid.cells(), 1));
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

// How the templates of an object are matched among themselves, from all of them.
struct SelfMatch {
  bool shifted = false;
  double per_half_cell = 0.0;  // the shift penalty, in the score's units
  double one_cell = 0.0;
};

SelfMatch self_match(const ObjectSpec& object, const std::vector<const Template*>& templates) {
  const double one_cell = one_voxel_of_score(object, templates);
  return {matched_shifted(object, templates), kShiftPenaltyVoxels * one_cell, one_cell};
}

// Template t against u, as a frame recorded as t would score against u.
double template_score(const Template& t, const Template& u, const ObjectSpec& object, const VoxelWeights* weights,
                      const SelfMatch& how) {
  double best = match_score(t.bits, u.bits, object.scoring, weights);
  if (!how.shifted) return best;
  const auto& shifts = search_shifts();
  for (std::size_t i = 0; i < t.shifted.size(); ++i)
    best = std::max(best, match_score(t.shifted[i], u.bits, object.scoring, weights) -
                              how.per_half_cell * shifts[i + 1].cwiseAbs().sum());
  return best;
}

// Leave-one-out: how well does each template match its own label without itself? Those scores are
// what a genuine frame of a known state can be expected to reach.
struct LeaveOneOut {
  std::vector<double> scores;
  std::vector<const Template*> of;  // the template of each score
  double median = 0.0;
  double sigma = 0.0;  // robust spread (MAD scaled to sigma), floored at one voxel
  double one_cell = 0.0;  // what one voxel more or less is worth in the score
};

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
std::optional<double> threshold_below(const LeaveOneOut& loo, double sigma_cells = 1.0) {
  if (loo.scores.empty()) return std::nullopt;
  const double lowest = *std::min_element(loo.scores.begin(), loo.scores.end());
  const double sigma = std::max(loo.sigma, sigma_cells * loo.one_cell);
  return std::clamp(std::min(lowest - loo.one_cell, loo.median - 4.0 * sigma), 0.0, 1.0);
}

// A label's own templates are fewer, and of a tight shape often near-identical (an empty bracket),
// so they sample less of the noise a frame brings: its `auto` threshold allows two cells' spread.
constexpr double kOwnLabelSigmaCells = 2.0;

// The warning of auto_threshold_outlier, from scores already computed.
std::optional<std::string> outlier_warning(const LeaveOneOut& loo, const ObjectSpec& object, double sigma_cells = 1.0) {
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

}  // namespace

std::optional<double> auto_reject_threshold(const ObjectSpec& object, const std::vector<const Template*>& templates,
                                            const VoxelWeights* weights) {
  return threshold_below(same_label_leave_one_out(object, templates, weights, self_match(object, templates)));
}

std::optional<std::string> auto_threshold_outlier(const ObjectSpec& object, const std::vector<const Template*>& templates,
                                                  const VoxelWeights* weights) {
  return outlier_warning(same_label_leave_one_out(object, templates, weights, self_match(object, templates)), object);
}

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

LabelThresholds same_threshold(const ObjectSpec& object, double reject_threshold) {
  return LabelThresholds(object.labels.size(), reject_threshold);
}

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

namespace {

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
                                                                     weights) -
                                                          per_half_cell * candidates[i].shift.cwiseAbs().sum();
                                        if (v > best.first) best = {v, i};
                                      }
                                      best.first = std::max(best.first, 0.0);
                                      return best;
                                    });
  c.signature = candidates[k].signature;
  c.shift = candidates[k].shift;
  if (thresholds_shifted) {
    // The templates were matched among themselves shifted too, so the threshold is of such scores.
    c.rejected = c.score < c.threshold;
  } else {
    // Templates recorded without their shifted reads: the threshold is of unshifted scores, and the
    // best over nine placements would let an obstruction through. A threshold of the winning label
    // alone is met by that label's templates alone.
    const auto zero = std::find_if(candidates.begin(), candidates.end(),
                                   [](const ShiftedSignature& s) { return s.shift.isZero(); });
    const Signature& unshifted = zero != candidates.end() ? zero->signature : candidates[k].signature;
    const bool own_label = !object.reject_below.per_label.empty();
    double plain = 0.0;
    for (const Template* t : templates)
      if (own_label ? t->label == c.best_match : object.has_label(t->label))
        plain = std::max(plain, match_score(unshifted, t->bits, object.scoring, weights));
    c.rejected = plain < c.threshold;
  }
  c.label = c.rejected ? object.on_reject : c.best_match;
  return c;
}

}  // namespace

Classification classify_shifted(const std::vector<ShiftedSignature>& candidates, std::size_t points,
                                const ObjectSpec& object, const std::vector<const Template*>& templates,
                                const LabelThresholds& thresholds, const VoxelWeights* weights) {
  const SelfMatch how = self_match(object, templates);
  return classify_shifted_as(candidates, points, object, templates, thresholds, weights, how.shifted,
                             how.per_half_cell);
}

ObjectMatcher::ObjectMatcher(const ObjectSpec& object, std::vector<const Template*> templates)
    : object_(object), templates_(std::move(templates)) {
  if (object_.scoring == Scoring::automatic) {
    choice_ = choose_scoring(object_, templates_);
    object_.scoring = choice_->scoring;
  }
  if (object_.scoring == Scoring::discriminative) weights_ = learn_voxel_weights(object_, templates_);
  const VoxelWeights* w = weights_.empty() ? nullptr : &weights_;
  const RejectRule& rule = object_.reject_below;
  const SelfMatch how = self_match(object_, templates_);
  thresholds_shifted_ = how.shifted;
  shift_penalty_ = how.per_half_cell;
  // One leave-one-out pass over `among` gives both an `auto` threshold and the warning about it.
  const auto automatic = [&](const std::vector<const Template*>& among, double sigma_cells) {
    const LeaveOneOut loo = same_label_leave_one_out(object_, among, w, how);
    const auto t = threshold_below(loo, sigma_cells);
    if (!t) auto_unavailable_ = true;
    if (auto warning = outlier_warning(loo, object_, sigma_cells))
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
    thresholds_[l] = automatic(own, kOwnLabelSigmaCells);
  }
}

Classification ObjectMatcher::classify(const Signature& signature, std::size_t points) const {
  return classify_signature(signature, points, object_, templates_, thresholds_, weights_.empty() ? nullptr : &weights_);
}

Classification ObjectMatcher::classify(const HalfCellOccupancy& half) const {
  const AreaOccupancy zero = shifted_occupancy(half, Eigen::Vector3i::Zero());
  return classify_shifted_as(shifted_signatures(half, object_.min_points), zero.points_in_area, object_, templates_,
                             thresholds_, weights_.empty() ? nullptr : &weights_, thresholds_shifted_, shift_penalty_);
}

Classification ObjectMatcher::classify(const Frame& frame, const Eigen::Isometry3d& W_T_S) const {
  if (object_.shift_search) return classify(count_half_cell_occupancy(frame.points, W_T_S, object_.area, object_.grid));
  const AreaOccupancy occ = count_area_occupancy(frame.points, W_T_S, object_.area, object_.grid);
  return classify(signature_from_counts(occ.counts, object_.min_points), occ.points_in_area);
}

SiteClassifier::SiteClassifier(const Site& site, TemplateStore& store) : site_(site), store_(store) { refresh(); }

void SiteClassifier::refresh() {
  if (!store_.refresh(site_) && loaded_) return;
  matchers_.clear();
  for (const auto& o : site_.objects) matchers_.emplace(o.id, ObjectMatcher(o, store_.for_object(o.id)));
  loaded_ = true;
}

LabelThresholds SiteClassifier::thresholds(const std::string& object_id) const {
  const auto it = matchers_.find(object_id);
  return it == matchers_.end() ? LabelThresholds{} : it->second.thresholds();
}

const ObjectMatcher* SiteClassifier::matcher(const std::string& object_id) const {
  const auto it = matchers_.find(object_id);
  return it == matchers_.end() || it->second.templates().empty() ? nullptr : &it->second;
}

Classification SiteClassifier::classify_object(const Frame& frame, const Eigen::Isometry3d& W_T_S,
                                               const ObjectSpec& object) {
  return matchers_.at(object.id).classify(frame, W_T_S);
}

std::vector<Classification> SiteClassifier::classify(const Frame& frame, const Eigen::Isometry3d& W_T_S,
                                                     const std::optional<std::string>& only) {
  std::vector<Classification> out;
  if (only) {
    out.push_back(classify_object(frame, W_T_S, site_.object(*only)));
    return out;
  }
  std::optional<ViewCone> cone;  // read off the frame only when an area comes up short of points
  const Eigen::Isometry3d S_T_W = W_T_S.inverse();
  for (const auto& o : site_.objects) {
    const ObjectMatcher& m = matchers_.at(o.id);
    if (m.templates().empty()) continue;  // nothing recorded for it yet: nothing to say
    std::optional<HalfCellOccupancy> half;
    if (o.shift_search) half = count_half_cell_occupancy(frame.points, W_T_S, o.area, o.grid);
    const AreaOccupancy occ = half ? shifted_occupancy(*half, Eigen::Vector3i::Zero())
                                   : count_area_occupancy(frame.points, W_T_S, o.area, o.grid);
    // In view: enough points in the area, or the area's centre inside the frame's view cone (an
    // obstruction close to the camera leaves the area empty, and that is worth reporting).
    const bool enough_points = occ.points_in_area >= std::max<std::size_t>(o.min_area_points, 1);
    if (!enough_points) {
      if (!cone) cone.emplace(frame);
      if (!cone->sees(S_T_W * o.area.center)) continue;
    }
    out.push_back(half ? m.classify(*half) : m.classify(signature_from_counts(occ.counts, o.min_points), occ.points_in_area));
  }
  return out;
}

}  // namespace cbostm
