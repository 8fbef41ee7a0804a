// Terminal tables laid out as the dissertation's tables 5.1-5.16: confusion matrix with true
// conditions as rows and predictions as columns, the per-label figures, then one row per model.
#include <cbostm/eval/metrics.hpp>

#include "eval/metrics_tables.hpp"
#include "eval/table.hpp"

#include <algorithm>
#include <string>

namespace cbostm {
namespace eval {

Table confusion_table(const ModelMetrics& m) {
  Table t;
  t.header.push_back("True");
  t.right.push_back(false);
  for (const auto& label : m.labels) {
    t.header.push_back(label);
    t.right.push_back(true);
  }
  for (std::size_t i = 0; i < m.labels.size(); ++i) {
    std::vector<std::string> row{m.labels[i]};
    for (std::size_t count : m.confusion[i]) row.push_back(std::to_string(count));
    t.rows.push_back(std::move(row));
  }
  return t;
}

Table per_label_table(const ModelMetrics& m) {
  Table t;
  t.header = {"Label", "Accuracy (%)", "Precision (%)", "Recall (%)", "F1 (%)", "Support"};
  t.right = {false, true, true, true, true, true};
  for (const LabelMetrics& l : m.per_label) {
    t.rows.push_back({l.label, percent(l.accuracy), percent(l.precision), percent(l.recall), percent(l.f1),
                      std::to_string(l.support)});
  }
  return t;
}

Table summary_table(const MetricsReport& report) {
  Table t;
  t.header = {"Model", "Accuracy (%)", "Precision (%)", "Recall (%)", "F1 (%)", "Support"};
  t.right = {false, true, true, true, true, true};
  for (const ModelMetrics& m : report.models) {
    t.rows.push_back({m.model, percent(m.accuracy), percent(m.precision), percent(m.recall), percent(m.f1),
                      std::to_string(m.support)});
  }
  return t;
}

Table robot_table(const MetricsReport& report) {
  Table t;
  t.header.push_back("Robot");
  t.right.push_back(false);
  for (const ModelMetrics& m : report.models) {
    t.header.push_back(m.model + " (%)");
    t.right.push_back(true);
  }
  for (const RobotMetrics& r : report.robots) {
    std::vector<std::string> row{r.robot};
    for (const ModelMetrics& whole : report.models) {
      const auto it = std::find_if(r.models.begin(), r.models.end(), [&](const ModelMetrics& m) { return m.model == whole.model; });
      row.push_back(it == r.models.end() ? "-" : percent(it->accuracy) + " (" + std::to_string(it->support) + ")");
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace eval

std::string metrics_tables(const MetricsReport& report) {
  std::string out;
  for (const ModelMetrics& m : report.models) {
    out += "Model " + m.model + ": confusion matrix (" + std::to_string(m.support) +
           (m.support == 1 ? " observation)\n\n" : " observations)\n\n");
    out += eval::confusion_table(m).text("Predicted", 1);
    out += "\nModel " + m.model + ": results per label\n\n";
    out += eval::per_label_table(m).text();
    out += '\n';
  }
  out += "Results per model\n\n";
  out += eval::summary_table(report).text();
  if (!report.robots.empty()) {
    out += "\nAccuracy per robot (frames in brackets)\n\n";
    out += eval::robot_table(report).text();
  }
  if (!report.pose.empty()) {
    out += "\nPose errors per model (median / 95th percentile / max over the frames with a pose)\n\n";
    out += eval::pose_table(report.pose).text();
  }
  return out;
}

}  // namespace cbostm
