// cboscan metrics: the chapter 5 tables (or metrics JSON) from any predictions CSV.
#include "commands.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/eval/metrics.hpp>
#include <cbostm/match/site.hpp>

#include <fmt/core.h>

#include <memory>
#include <string>

namespace cboscan {
namespace {

struct MetricsOptions {
  std::string predictions;
  std::string site;
  bool json = false;
  std::size_t max_labels = cbostm::kMaxLabelsPerModel;
};

void run(const MetricsOptions& o) {
  const auto predictions = cbostm::read_predictions_csv(o.predictions, o.max_labels);
  if (predictions.empty()) throw cbostm::Error(o.predictions + ": no predictions, only a header");
  std::map<std::string, std::vector<std::string>> order;
  if (!o.site.empty()) order = cbostm::site_label_order(cbostm::load_site(o.site));
  const cbostm::MetricsReport report = cbostm::compute_metrics(predictions, order, o.max_labels);
  for (const auto& w : report.warnings) fmt::print(stderr, "cboscan: warning: {}\n", cbostm::one_line(w));
  if (o.json) {
    fmt::print("{}\n", cbostm::metrics_json(report));
  } else {
    fmt::print("{}", cbostm::metrics_tables(report));
  }
}

}  // namespace

void add_metrics_command(CLI::App& app) {
  auto opts = std::make_shared<MetricsOptions>();
  CLI::App* cmd = app.add_subcommand("metrics", "Score a predictions CSV: confusion matrix and metrics per model");
  cmd->footer(
      "PREDICTIONS is a CSV whose header names at least the columns model, truth and predicted\n"
      "(any order; file, object and score are optional), as written by 'cboscan eval --out'.\n"
      "Per label: one-vs-rest accuracy, precision, recall and F1; per model: accuracy = correct/total,\n"
      "precision, recall and F1 = unweighted means over the labels. 0/0 is reported as 0 with a\n"
      "warning on stderr. Labels come in order of first appearance, or in site order with --site.");
  cmd->add_option("predictions", opts->predictions, "Predictions CSV (model,truth,predicted,...)")->required();
  cmd->add_flag("--json", opts->json, "Print the metrics as JSON instead of tables (schema in docs/metrics.md)");
  cmd->add_option("--site", opts->site, "Site file whose objects give each model's label order");
  cmd->add_option("--max-labels", opts->max_labels,
                  "Refuse a model with more distinct labels than this (its confusion matrix grows with the square)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  cmd->callback([opts] { run(*opts); });
}

}  // namespace cboscan
