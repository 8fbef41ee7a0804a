// The pose errors as a table (terminal text and the Markdown report): one row per model.
#include <cbostm/eval/pose_metrics.hpp>

#include "eval/metrics_tables.hpp"
#include "eval/table.hpp"

#include <fmt/core.h>

#include <cmath>

namespace cbostm {
namespace eval {
namespace {

// "median / p95 / max" with `scale` applied (m -> cm); "-" when nothing was measured.
std::string triple(const ErrorStats& s, double scale, int decimals) {
  if (s.count == 0) return "-";
  auto f = [&](double v) { return fmt::format("{:.{}f}", v * scale, decimals); };
  return f(s.median) + " / " + f(s.p95) + " / " + f(s.max);
}

std::string reasons(const ModelPoseMetrics& m) {
  std::string out = std::to_string(m.without_pose);
  if (m.reasons.empty()) return out;
  out += " (";
  for (std::size_t i = 0; i < m.reasons.size(); ++i)
    out += fmt::format("{}{}: {}", i ? ", " : "", m.reasons[i].first, m.reasons[i].second);
  return out + ")";
}

}  // namespace

Table pose_table(const std::vector<ModelPoseMetrics>& models) {
  Table t;
  t.header = {"Model", "Frames", "Pose", "No pose (why)", "Position error (cm) med / p95 / max",
              "Rotation error (deg) med / p95 / max", "Angle error (deg) med / p95 / max"};
  t.right = {false, true, true, false, true, true, true};
  for (const ModelPoseMetrics& m : models)
    t.rows.push_back({m.model, std::to_string(m.frames), std::to_string(m.with_pose), reasons(m),
                      triple(m.position_m, 100.0, 2), triple(m.rotation_deg, 1.0, 2), triple(m.angle_deg, 1.0, 2)});
  return t;
}

}  // namespace eval

std::string pose_metrics_table(const std::vector<ModelPoseMetrics>& models) { return eval::pose_table(models).text(); }

}  // namespace cbostm
