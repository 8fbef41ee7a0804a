#pragma once
// An evaluation report a person can look at: report.md with a summary, per model a bar chart and
// a confusion heat map (SVG), the tables in Markdown, and the warnings.
#include <cbostm/eval/metrics.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace cbostm {

struct ReportContext {
  std::string title;         // e.g. "cbostm evaluation"
  std::string dataset;       // what was evaluated, e.g. a folder or a site file
  std::string command;       // the command line that produced it
  std::string generated_at;  // e.g. an ISO 8601 UTC time
};

// What the report shows beyond the metrics, where the caller has it (an evaluation does).
struct ReportDetails {
  std::vector<Prediction> predictions;  // every frame: the misread ones are listed, the scores plotted
  // Per prediction (same order; may be shorter or empty): the picture of what the classifier saw
  // (cboscan show), relative to the report's folder; empty where there is none.
  std::vector<std::string> pictures;
};

// Writes DIR/report.md, DIR/summary.svg (bars per model, on an axis that starts where the values
// do) and, per model, DIR/<model>_confusion.svg (rows truth, columns predicted, cells shaded by the
// row fraction with the count printed) and, with predictions that carry scores,
// DIR/<model>_scores.svg (each frame's best score per true label, right or wrong, against the
// reject threshold); report.md lists the frames read wrong, with their pictures. Creates DIR if
// needed; each file is written atomically. Model names are made file-name safe (characters other
// than [A-Za-z0-9._-] become '_').
void write_report(const std::filesystem::path& dir, const MetricsReport& report, const ReportContext& context,
                  const ReportDetails& details = {});

// The SVG documents on their own, for callers that place them elsewhere.
[[nodiscard]] std::string metrics_bar_chart_svg(const ModelMetrics& model);   // bars per label (not in the report)
[[nodiscard]] std::string confusion_heatmap_svg(const ModelMetrics& model);   // rows truth
[[nodiscard]] std::string summary_bar_chart_svg(const MetricsReport& report);  // bars per model
// Dots of the predictions of `model` (those with a score), a row per true label.
[[nodiscard]] std::string score_distribution_svg(const std::string& model, const std::vector<std::string>& labels,
                                                 const std::vector<Prediction>& predictions);

}  // namespace cbostm
