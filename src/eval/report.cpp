// report.md: what was evaluated, a summary of all models, then per model its pictures (confusion
// heat map, score distribution), the confusion matrix and the per-label table, the frames read
// wrong with what the classifier saw, and last every warning.
#include <cbostm/core/error.hpp>
#include <cbostm/eval/report.hpp>

#include "util/atomic_file.hpp"
#include "eval/metrics_tables.hpp"
#include "eval/table.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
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

std::string score_text(double v) { return std::isfinite(v) ? fmt::format("{:.3f}", v) : std::string("-"); }

// The frames read wrong: a table, then the picture of each that has one.
std::string misread_section(const ReportDetails& details) {
  std::vector<std::size_t> wrong;
  for (std::size_t i = 0; i < details.predictions.size(); ++i)
    if (details.predictions[i].predicted != details.predictions[i].truth) wrong.push_back(i);
  if (details.predictions.empty()) return {};
  std::string md = "## Frames read wrong\n\n";
  if (wrong.empty()) return md + "None: every test frame was read right.\n\n";
  md += plural(wrong.size(), "frame", "frames") + " of " + std::to_string(details.predictions.size()) +
        ". Margin: the best score less the runner-up's (a small margin is a near miss, a large one a confident "
        "error).\n\n";
  eval::Table t;
  t.header = {"File", "Object", "Truth", "Predicted", "Score", "Runner-up", "Margin", "Picture"};
  t.right = {false, false, false, false, true, false, true, false};
  std::string pictures;
  for (const std::size_t i : wrong) {
    const Prediction& p = details.predictions[i];
    const std::string picture = i < details.pictures.size() ? details.pictures[i] : std::string();
    const double margin = std::isfinite(p.score) && std::isfinite(p.runner_up_score) ? p.score - p.runner_up_score : NAN;
    t.rows.push_back({code_span(p.file), eval::md_escape(p.object), eval::md_escape(p.truth), eval::md_escape(p.predicted),
                      score_text(p.score),
                      p.runner_up.empty() ? "-" : eval::md_escape(p.runner_up) + " " + score_text(p.runner_up_score),
                      score_text(margin), picture.empty() ? "-" : "[picture](" + picture + ")"});
    if (!picture.empty())
      pictures += "![" + eval::md_escape(p.file) + ": " + eval::md_escape(p.truth) + " read as " + eval::md_escape(p.predicted) +
                  "](" + picture + ")\n\n";
  }
  md += t.markdown() + "\n";
  if (!pictures.empty()) md += "### What the classifier saw\n\nMade by `cboscan show` for each frame above.\n\n" + pictures;
  return md;
}

}  // namespace

void write_report(const std::filesystem::path& dir, const MetricsReport& report, const ReportContext& context,
                  const ReportDetails& details) {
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

  std::vector<bool> has_scores;
  for (const ModelMetrics& m : report.models)
    has_scores.push_back(std::any_of(details.predictions.begin(), details.predictions.end(),
                                     [&](const Prediction& p) { return p.model == m.model && std::isfinite(p.score); }));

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
    if (!report.robots.empty()) {
      md += "### Accuracy per robot\n\nEach robot's frames alone (their number in brackets): templates recorded by "
            "one robot should serve the others as well as their own.\n\n";
      md += escaped(eval::robot_table(report)).markdown() + "\n";
    }
  }

  for (std::size_t i = 0; i < report.models.size(); ++i) {
    const ModelMetrics& m = report.models[i];
    const std::string name = eval::md_escape(m.model);
    md += "## Model " + name + "\n\n";
    md += plural(m.support, "observation", "observations") + ", " + plural(m.labels.size(), "label", "labels") +
          ": accuracy " + eval::percent(m.accuracy) + " %, F1 " + eval::percent(m.f1) + " %.\n\n";
    md += "![" + name + ": confusion matrix](" + stems[i] + "_confusion.svg)\n\n";
    if (has_scores[i]) {
      md += "![" + name + ": best score per frame against the reject threshold](" + stems[i] + "_scores.svg)\n\n";
      md += "Each dot is a test frame's best template score, in the row of its true label: green read right, red read "
            "wrong; the dashed line is the reject threshold in force. Right and wrong reads that overlap in score are "
            "what no threshold can separate.\n\n";
    }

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

  md += misread_section(details);

  md += "## Warnings\n\n";
  if (report.warnings.empty()) {
    md += "None.\n";
  } else {
    for (const auto& w : report.warnings) md += "- " + eval::md_escape(w) + "\n";
  }

  if (!report.models.empty()) write_file_atomically(dir / "summary.svg", summary_bar_chart_svg(report));
  for (std::size_t i = 0; i < report.models.size(); ++i) {
    write_file_atomically(dir / (stems[i] + "_confusion.svg"), confusion_heatmap_svg(report.models[i]));
    if (has_scores[i])
      write_file_atomically(dir / (stems[i] + "_scores.svg"),
                            score_distribution_svg(report.models[i].model, report.models[i].labels, details.predictions));
  }
  // Last, so a report.md on disk always finds its pictures.
  write_file_atomically(dir / "report.md", md);
}

}  // namespace cbostm
