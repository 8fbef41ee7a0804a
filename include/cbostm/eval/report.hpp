#pragma once
// An evaluation report a person can look at: report.md with a summary, per model a bar chart and
// a confusion heat map (SVG), the tables in Markdown, and the warnings.
#include <cbostm/eval/metrics.hpp>

#include <filesystem>
#include <string>

namespace cbostm {

struct ReportContext {
  std::string title;         // e.g. "cbostm evaluation"
  std::string dataset;       // what was evaluated, e.g. a folder or a site file
  std::string command;       // the command line that produced it
  std::string generated_at;  // e.g. an ISO 8601 UTC time
};

// Writes DIR/report.md, DIR/summary.svg (bars per model) and, per model, DIR/<model>_metrics.svg
// (bars per label: accuracy, precision, recall, F1) and DIR/<model>_confusion.svg (rows truth,
// columns predicted, cells shaded by the row fraction with the count printed). Creates DIR if needed; each file is written atomically.
// Model names are made file-name safe (characters other than [A-Za-z0-9._-] become '_').
void write_report(const std::filesystem::path& dir, const MetricsReport& report,
                  const ReportContext& context);

// The SVG documents on their own, for callers that place them elsewhere.
[[nodiscard]] std::string metrics_bar_chart_svg(const ModelMetrics& model);   // bars per label
[[nodiscard]] std::string confusion_heatmap_svg(const ModelMetrics& model);   // rows truth
[[nodiscard]] std::string summary_bar_chart_svg(const MetricsReport& report);  // bars per model

}  // namespace cbostm
