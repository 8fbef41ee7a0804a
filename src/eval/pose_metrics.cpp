// Scoring one pose estimate against its truth, and the per-model summary (include/cbostm/eval/pose_metrics.hpp).
#include <cbostm/eval/pose_metrics.hpp>

#include <cbostm/match/classifier.hpp>
#include <cbostm/core/error.hpp>
#include <cbostm/pose/pose_estimator.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace cbostm {

PoseObservation score_pose(const PoseTruth& truth, const PoseEstimate* estimate, const std::string& reason,
                           const std::vector<Eigen::Isometry3d>& symmetries) {
  PoseObservation o;
  o.truth_pose = truth.W_T_O.has_value();
  o.truth_angle = truth.angle_deg.has_value();
  o.estimated = estimate != nullptr;
  if (!estimate) {
    o.reason = reason.empty() ? "no pose" : reason;
    return o;
  }
  o.fitness = estimate->fitness;
  if (estimate->angle_deg) o.angle_deg = *estimate->angle_deg;
  if (truth.W_T_O) {
    const PoseError e = pose_error(estimate->W_T_O, *truth.W_T_O, symmetries);
    o.position_m = e.position_m;
    o.rotation_deg = e.rotation_deg;
  }
  if (truth.angle_deg && estimate->angle_deg) {
    // The turn between the two angles: 350 deg apart is 10 deg off.
    const double d = std::fmod(std::abs(*estimate->angle_deg - *truth.angle_deg), 360.0);
    o.angle_error_deg = std::min(d, 360.0 - d);
  }
  return o;
}

double percentile(std::vector<double> values, double p) {
  if (!(p >= 0.0 && p <= 100.0)) throw Error(fmt::format("percentile: p = {} is not in [0, 100]", p));
  std::erase_if(values, [](double v) { return std::isnan(v); });
  if (values.empty()) return kNoValue;
  std::sort(values.begin(), values.end());
  const double h = static_cast<double>(values.size() - 1) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

ErrorStats error_stats(const std::vector<double>& values) {
  ErrorStats s;
  s.count = static_cast<std::size_t>(std::count_if(values.begin(), values.end(), [](double v) { return !std::isnan(v); }));
  if (s.count == 0) return s;
  s.median = percentile(values, 50.0);
  s.p95 = percentile(values, 95.0);
  s.max = percentile(values, 100.0);
  return s;
}

std::string reason_kind(const std::string& reason) {
  std::string kind = reason.substr(0, reason.find(':'));
  while (!kind.empty() && kind.back() == ' ') kind.pop_back();
  return kind.empty() ? "no pose" : kind;
}

std::vector<ModelPoseMetrics> compute_pose_metrics(const std::vector<PoseObservation>& observations) {
  struct Acc {
    ModelPoseMetrics m;
    std::map<std::string, std::size_t> reasons;
    std::vector<double> position, rotation, angle;
  };
  std::vector<Acc> models;
  for (const PoseObservation& o : observations) {
    if (!o.truth_pose && !o.truth_angle) continue;
    auto it = std::find_if(models.begin(), models.end(), [&](const Acc& a) { return a.m.model == o.model; });
    if (it == models.end()) {
      models.emplace_back();
      models.back().m.model = o.model;
      it = models.end() - 1;
    }
    ++it->m.frames;
    if (!o.estimated) {
      ++it->m.without_pose;
      ++it->reasons[reason_kind(o.reason)];
      continue;
    }
    ++it->m.with_pose;
    it->position.push_back(o.position_m);
    it->rotation.push_back(o.rotation_deg);
    it->angle.push_back(o.angle_error_deg);
  }
  std::vector<ModelPoseMetrics> out;
  for (Acc& a : models) {
    a.m.reasons.assign(a.reasons.begin(), a.reasons.end());
    std::stable_sort(a.m.reasons.begin(), a.m.reasons.end(),
                     [](const auto& x, const auto& y) { return x.second > y.second; });
    a.m.position_m = error_stats(a.position);
    a.m.rotation_deg = error_stats(a.rotation);
    a.m.angle_deg = error_stats(a.angle);
    out.push_back(std::move(a.m));
  }
  return out;
}

}  // namespace cbostm
