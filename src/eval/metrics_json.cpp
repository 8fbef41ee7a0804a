// metrics.json: the figures of a MetricsReport keyed by model and label (schema in docs/metrics.md).
#include "util/json.hpp"
#include <cbostm/eval/metrics.hpp>

#include <algorithm>

namespace cbostm {
namespace {

void stats_json(JsonWriter& w, const char* name, const ErrorStats& s) {
  w.key(name).begin_object();
  w.key("count").value(s.count);
  w.key("median").value(s.median);  // null when count is 0
  w.key("p95").value(s.p95);
  w.key("max").value(s.max);
  w.end_object();
}

void pose_json(JsonWriter& w, const ModelPoseMetrics& p) {
  w.key("pose_error").begin_object();
  w.key("frames").value(p.frames);
  w.key("with_pose").value(p.with_pose);
  w.key("without_pose").value(p.without_pose);
  w.key("no_pose_reasons").begin_object();
  for (const auto& [reason, count] : p.reasons) w.key(reason).value(count);
  w.end_object();
  stats_json(w, "position_m", p.position_m);
  stats_json(w, "rotation_deg", p.rotation_deg);
  stats_json(w, "angle_deg", p.angle_deg);
  w.end_object();
}

// support, accuracy, precision, recall, f1 of a model (or of one robot's frames of it).
void model_figures_json(JsonWriter& w, const ModelMetrics& m) {
  w.key("support").value(m.support);
  w.key("accuracy").value(m.accuracy);
  w.key("precision").value(m.precision);
  w.key("recall").value(m.recall);
  w.key("f1").value(m.f1);
}

}  // namespace

std::string metrics_json(const MetricsReport& report) {
  JsonWriter w;
  w.begin_object().key("models").begin_object();
  for (const ModelMetrics& m : report.models) {
    w.key(m.model).begin_object();
    w.key("labels").begin_array();
    for (const auto& label : m.labels) w.value(label);
    w.end_array();
    w.key("confusion").begin_array();
    for (const auto& row : m.confusion) {
      w.begin_array();
      for (std::size_t count : row) w.value(count);
      w.end_array();
    }
    w.end_array();
    model_figures_json(w, m);
    w.key("per_label").begin_object();
    for (const LabelMetrics& l : m.per_label) {
      w.key(l.label).begin_object();
      w.key("accuracy").value(l.accuracy);
      w.key("precision").value(l.precision);
      w.key("recall").value(l.recall);
      w.key("f1").value(l.f1);
      w.key("support").value(l.support);
      w.end_object();
    }
    w.end_object();
    const auto pose = std::find_if(report.pose.begin(), report.pose.end(),
                                   [&](const ModelPoseMetrics& p) { return p.model == m.model; });
    if (pose != report.pose.end()) pose_json(w, *pose);
    w.end_object();
  }
  w.end_object();
  if (!report.robots.empty()) {
    w.key("robots").begin_object();
    for (const RobotMetrics& r : report.robots) {
      w.key(r.robot).begin_object();
      for (const ModelMetrics& m : r.models) {
        w.key(m.model).begin_object();
        model_figures_json(w, m);
        w.end_object();
      }
      w.end_object();
    }
    w.end_object();
  }
  w.key("warnings").begin_array();
  for (const auto& warning : report.warnings) w.value(warning);
  w.end_array();
  w.end_object();
  return w.str();
}

}  // namespace cbostm
