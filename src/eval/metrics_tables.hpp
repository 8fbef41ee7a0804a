#pragma once
// The tables of a MetricsReport, shared by the terminal text and the Markdown report.
#include <cbostm/eval/metrics.hpp>

#include "eval/table.hpp"

namespace cbostm::eval {

[[nodiscard]] Table confusion_table(const ModelMetrics& m);   // rows true, columns predicted
[[nodiscard]] Table per_label_table(const ModelMetrics& m);   // Label | Accuracy (%) | ... | Support
[[nodiscard]] Table summary_table(const MetricsReport& report);  // Model | Accuracy (%) | ... | Support
// Robot | <model> accuracy (%) | ... with the support in brackets; "-" where a robot saw none.
[[nodiscard]] Table robot_table(const MetricsReport& report);
[[nodiscard]] Table pose_table(const std::vector<ModelPoseMetrics>& models);  // Model | Frames | Pose | ...

}  // namespace cbostm::eval
