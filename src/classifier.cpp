#include <cbostm/classifier.hpp>

#include <cbostm/error.hpp>
#include <cbostm/occupancy.hpp>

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

}  // namespace

double match_score(const Signature& s, const Signature& t, Scoring scoring) {
  if (s.size() != t.size() || s.size() == 0) return 0.0;
  if (scoring == Scoring::jaccard) {
    const std::size_t u = union_bits(s, t);
    return u == 0 ? 1.0 : static_cast<double>(common_bits(s, t)) / static_cast<double>(u);
  }
  return static_cast<double>(agreeing_bits(s, t)) / static_cast<double>(s.size());
}

std::optional<double> auto_reject_threshold(const ObjectSpec& object, const std::vector<const Template*>& templates) {
  // Leave-one-out: how well does each template match its own label without itself? Those scores
  // are what a genuine frame of a known state can be expected to reach.
  std::vector<double> loo;
  for (const Template* t : templates) {
    double best = -1.0;
    for (const Template* u : templates)
      if (u != t && u->label == t->label) best = std::max(best, match_score(t->bits, u->bits, object.scoring));
    if (best >= 0.0) loo.push_back(best);
  }
  if (loo.empty()) return std::nullopt;
  // Robust spread (MAD scaled to sigma), floored at one voxel so identical templates still leave
  // room for a frame one cell off.
  const double med = median_of(loo);
  std::vector<double> dev;
  for (double v : loo) dev.push_back(std::abs(v - med));
  const double one_cell = 1.0 / static_cast<double>(object.grid.cells());
  const double sigma = std::max(1.4826 * median_of(dev), one_cell);
  const double lowest = *std::min_element(loo.begin(), loo.end());
  return std::clamp(std::min(lowest - one_cell, med - 4.0 * sigma), 0.0, 1.0);
}

Classification classify_signature(const Signature& signature, std::size_t points, const ObjectSpec& object,
                                  const std::vector<const Template*>& templates, double reject_threshold) {
  Classification c;
  c.object_id = object.id;
  c.model = object.model;
  c.points = points;
  c.threshold = reject_threshold;
  c.signature = signature;
  if (templates.empty()) throw Error(fmt::format("no templates for object '{}': record some first", object.id));

  // Best score per label; labels in report order make ties deterministic.
  std::vector<double> best(object.labels.size(), -1.0);
  for (const Template* t : templates) {
    const auto it = std::find(object.labels.begin(), object.labels.end(), t->label);
    if (it == object.labels.end()) continue;
    if (t->bits.size() != signature.size())
      throw Error(fmt::format("{}: grid: {} bits, but object '{}' has {}", t->file.string(), t->bits.size(), object.id,
                              signature.size()));
    auto& b = best[static_cast<std::size_t>(it - object.labels.begin())];
    b = std::max(b, match_score(signature, t->bits, object.scoring));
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
  c.rejected = c.score < reject_threshold;
  c.label = c.rejected ? object.on_reject : c.best_match;
  return c;
}

SiteClassifier::SiteClassifier(const Site& site, TemplateStore& store) : site_(site), store_(store) { refresh(); }

void SiteClassifier::refresh() {
  if (!store_.refresh(site_) && !thresholds_.empty()) return;
  thresholds_.clear();
  for (const auto& o : site_.objects) {
    double t = 0.0;
    if (o.reject_below.kind == RejectRule::Kind::fixed) t = o.reject_below.threshold;
    if (o.reject_below.kind == RejectRule::Kind::automatic) t = auto_reject_threshold(o, store_.for_object(o.id)).value_or(0.0);
    thresholds_[o.id] = t;
  }
}

double SiteClassifier::threshold(const std::string& object_id) const {
  const auto it = thresholds_.find(object_id);
  return it == thresholds_.end() ? 0.0 : it->second;
}

Classification SiteClassifier::classify_object(const Frame& frame, const Eigen::Isometry3d& W_T_S,
                                               const ObjectSpec& object) {
  const AreaOccupancy occ = count_area_occupancy(frame.points, W_T_S, object.area, object.grid);
  return classify_signature(signature_from_counts(occ.counts, object.min_points), occ.points_in_area, object,
                            store_.for_object(object.id), threshold(object.id));
}

std::vector<Classification> SiteClassifier::classify(const Frame& frame, const Eigen::Isometry3d& W_T_S,
                                                     const std::optional<std::string>& only) {
  std::vector<Classification> out;
  if (only) {
    out.push_back(classify_object(frame, W_T_S, site_.object(*only)));
    return out;
  }
  for (const auto& o : site_.objects) {
    const AreaOccupancy occ = count_area_occupancy(frame.points, W_T_S, o.area, o.grid);
    if (occ.points_in_area < std::max<std::size_t>(o.min_area_points, 1)) continue;  // not in view
    const auto templates = store_.for_object(o.id);
    if (templates.empty()) continue;  // nothing recorded for it yet: nothing to say
    out.push_back(classify_signature(signature_from_counts(occ.counts, o.min_points), occ.points_in_area, o, templates,
                                     threshold(o.id)));
  }
  return out;
}

}  // namespace cbostm
