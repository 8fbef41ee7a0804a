// cboscan eval: record templates from train/, classify test/, score per model (chapter 5 tables).
#include "cli_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include <cbostm/eval/evaluation.hpp>
#include <cbostm/eval/registration_metrics.hpp>

#include <fmt/core.h>

#include <memory>
#include <optional>
#include <string>

namespace cboscan {
namespace {

struct EvalOptions {
  std::string dataset;
  std::string templates;
  std::string out;
  bool json = false;
  bool sensor_truth = false;
  bool register_frames = false;
  bool quiet = false;
  unsigned jobs = 0;
};

void run(const EvalOptions& o) {
  const std::filesystem::path dataset = o.dataset;
  cbostm::EvaluationOptions options;
  if (!o.templates.empty()) options.templates = o.templates;
  options.sensor_truth = o.sensor_truth;
  options.register_frames = o.register_frames;
  options.jobs = o.jobs;
  options.recorded_at = utc_now_iso8601();
  std::optional<ProgressBar> bar;
  options.progress = progress_bars(bar, o.quiet);
  const cbostm::Evaluation ev = cbostm::evaluate_dataset(dataset, options);
  if (!o.json)
    for (const auto& line : ev.scoring) fmt::print("{}\n", line);
  for (const auto& w : ev.warnings) fmt::print(stderr, "cboscan: warning: {}\n", w);
  for (const auto& w : ev.report.warnings) fmt::print(stderr, "cboscan: warning: {}\n", w);
  if (o.json) {
    fmt::print("{}\n", cbostm::metrics_json(ev.report));
  } else {
    fmt::print("{} templates, {} test frames\n\n{}", ev.templates.size(), ev.predictions.size(),
               cbostm::metrics_tables(ev.report));
    if (!ev.registrations.empty()) fmt::print("\n{}", cbostm::registration_summary(ev.registrations));
  }
  if (!o.out.empty()) {
    cbostm::write_evaluation(o.out, ev, {"cbostm evaluation", dataset.string(), "cboscan eval " + o.dataset, utc_now_iso8601()});
    if (!o.json) fmt::print("\nwrote {}/predictions.csv, metrics.json, report.md\n", o.out);
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto opts = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "Record templates from DATASET/train, classify DATASET/test and score them");
  cmd->add_option("dataset", opts->dataset, "Dataset folder (site.yaml, train/, test/)")->required();
  cmd->add_option("--templates", opts->templates, "Use this template store instead of recording from train/");
  cmd->add_option("--out", opts->out, "Write predictions.csv, metrics.json, report.md (+ SVG charts) and templates/ here");
  cmd->add_flag("--json", opts->json, "Print the metrics as JSON");
  cmd->add_flag("--sensor-truth", opts->sensor_truth,
                "Estimate poses from the true sensor pose in each frame's truth (sensor_pose) instead of its "
                "VIEWPOINT, to measure the estimator without the localisation error (the voxels still use the "
                "VIEWPOINT; a label taken from a hinge angle follows the pose)");
  cmd->add_flag("--register", opts->register_frames,
                "Align each frame to its area's static surroundings (a reference built from train/) before the crop, "
                "and report the sensor pose's error before and after (issue 16)");
  cmd->add_option("--jobs", opts->jobs, "Worker threads (default: all cores)");
  cmd->add_flag("--quiet", opts->quiet, "No progress on stderr");
  cmd->callback([opts] { run(*opts); });
}

}  // namespace cboscan
