// report.md: what was evaluated, a summary of all models, then per model its pictures, the
// confusion matrix and the per-label table, and last every warning.
#include <cbostm/core/error.hpp>
#include <cbostm/eval/report.hpp>

#include "util/atomic_file.hpp"
#include "eval/metrics_tables.hpp"
#include "eval/table.hpp"

#include <set>
#include <system_error>

namespace cbostm {
namespace {

// A model name as a file name: anything outside [A-Za-z0-9._-] becomes '_', and a leading dot is
// avoided so the picture is never hidden.
std::string file_stem(const std::string& model) {
  std::string out;
  for (char c : model) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    out += ok ? c : '_';
  }
  if (out.empty() || out[0] == '.') out.insert(out.begin(), '_');
  return out;
}

eval::Table escaped(eval::Table t) {
  for (auto& h : t.header) h = eval::md_escape(h);
  for (auto& row : t.rows) {
    for (auto& cell : row) cell = eval::md_escape(cell);
  }
  return t;
}

// Inline code that survives backticks inside the text.
std::string code_span(const std::string& s) {
  const std::string fence = s.find('`') == std::string::npos ? "`" : "`` ";
  const std::string close = fence == "`" ? "`" : " ``";
  return fence + s + close;
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

void write_report(const std::filesystem::path& dir, const MetricsReport& report, const ReportContext& context) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir.string() + ": cannot create the report folder: " + ec.message());

  // One stem per model, unique even when two names sanitise alike.
  std::vector<std::string> stems;
  std::set<std::string> taken{"summary", "report"};
  for (const ModelMetrics& m : report.models) {
    std::string stem = file_stem(m.model);
    for (int n = 2; taken.count(stem) > 0; ++n) stem = file_stem(m.model) + "-" + std::to_string(n);
    taken.insert(stem);
    stems.push_back(stem);
  }

  std::string md = "# " + eval::md_escape(context.title.empty() ? "Evaluation report" : context.title) + "\n\n";
  md += "| | |\n| :--- | :--- |\n";
  md += "| Dataset | " + eval::md_escape(context.dataset) + " |\n";
  md += "| Command | " + (context.command.empty() ? std::string() : code_span(context.command)) + " |\n";
  md += "| Generated | " + eval::md_escape(context.generated_at) + " |\n";
  std::size_t total = 0;
  for (const ModelMetrics& m : report.models) total += m.support;
  md += "| Observations | " + std::to_string(total) + " in " + plural(report.models.size(), "model", "models") +
        " |\n\n";

  md += "## Summary\n\n";
  if (report.models.empty()) {
    md += "No predictions were evaluated.\n\n";
  } else {
    md += "![Accuracy, precision, recall and F1 per model](summary.svg)\n\n";
    md += escaped(eval::summary_table(report)).markdown() + "\n";
    md += "Accuracy is the share of correct predictions; precision, recall and F1 are unweighted means over the "
          "labels of the model, so a rare label counts as much as a common one.\n\n";
  }

  for (std::size_t i = 0; i < report.models.size(); ++i) {
    const ModelMetrics& m = report.models[i];
    const std::string name = eval::md_escape(m.model);
    md += "## Model " + name + "\n\n";
    md += plural(m.support, "observation", "observations") + ", " + plural(m.labels.size(), "label", "labels") +
          ": accuracy " + eval::percent(m.accuracy) + " %, F1 " + eval::percent(m.f1) + " %.\n\n";
    md += "![" + name + ": accuracy, precision, recall and F1 per label](" + stems[i] + "_metrics.svg)\n";
    md += "![" + name + ": confusion matrix](" + stems[i] + "_confusion.svg)\n\n";

    md += "### Confusion matrix\n\nRows are the true states, columns the predicted ones; the diagonal (bold) is "
          "correct.\n\n";
    eval::Table confusion = escaped(eval::confusion_table(m));
    confusion.header[0] = "True \\ Predicted";
    for (std::size_t r = 0; r < confusion.rows.size(); ++r) {
      confusion.rows[r][0] = "**" + confusion.rows[r][0] + "**";
      confusion.rows[r][r + 1] = "**" + confusion.rows[r][r + 1] + "**";
    }
    md += confusion.markdown() + "\n";
    md += "### Results per label\n\n";
    md += escaped(eval::per_label_table(m)).markdown() + "\n";
  }

  if (!report.pose.empty()) {
    md += "## Pose errors\n\n";
    md += "Per model, over the test frames whose truth carries a pose or an opening angle: median / 95th "
          "percentile / maximum of the position error (cm), the rotation error (the angle of "
          "R_est^-1 R_true, least over the model's symmetries) and the opening-angle error |est - truth| (deg), "
          "over the frames that got a pose. Definitions in docs/metrics.md.\n\n";
    md += escaped(eval::pose_table(report.pose)).markdown() + "\n";
  }

  md += "## Warnings\n\n";
  if (report.warnings.empty()) {
    md += "None.\n";
  } else {
    for (const auto& w : report.warnings) md += "- " + eval::md_escape(w) + "\n";
  }

  if (!report.models.empty()) write_file_atomically(dir / "summary.svg", summary_bar_chart_svg(report));
  for (std::size_t i = 0; i < report.models.size(); ++i) {
    write_file_atomically(dir / (stems[i] + "_metrics.svg"), metrics_bar_chart_svg(report.models[i]));
    write_file_atomically(dir / (stems[i] + "_confusion.svg"), confusion_heatmap_svg(report.models[i]));
  }
  // Last, so a report.md on disk always finds its pictures.
  write_file_atomically(dir / "report.md", md);
}

}  // namespace cbostm
