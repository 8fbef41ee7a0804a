#pragma once
// The evaluation protocol of `cboscan eval` (docs/metrics.md): templates recorded from a dataset's
// train/ split (or given), every frame of test/ inspected for the object its folder names, the
// predictions and pose errors scored per model as in chapter 5 of the seed.
#include <cbostm/core/progress.hpp>
#include <cbostm/eval/metrics.hpp>
#include <cbostm/eval/pose_metrics.hpp>
#include <cbostm/eval/report.hpp>
#include <cbostm/inspector.hpp>
#include <cbostm/match/template_store.hpp>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cbostm {

// How far a long evaluation got (core/progress.hpp).
using EvaluationProgress = Progress;

struct EvaluationOptions {
  std::optional<std::filesystem::path> templates;  // a template store to use instead of recording from train/
  // Fit poses from the true sensor pose in each frame's truth (sensor_pose) instead of its
  // VIEWPOINT, to measure the estimator without the localisation error; the voxels still use the
  // VIEWPOINT, and a label taken from a hinge's opening follows the pose.
  bool sensor_truth = false;
  unsigned jobs = 0;            // worker threads; 0 = all cores
  std::string recorded_at;      // ISO 8601 UTC time stamped on templates recorded from train/
  EvaluationProgress progress;
};

struct Evaluation {
  std::filesystem::path dataset;    // as given to evaluate_dataset
  std::vector<Template> templates;  // as used (recorded from train/, sources relative to the dataset)
  // The site and what classified the test frames (over `templates`), kept to draw the misread ones.
  std::shared_ptr<const Site> site;
  std::shared_ptr<const Inspector> inspector;
  bool recorded = false;            // the templates were recorded from train/ (not given)
  std::vector<Prediction> predictions;
  std::vector<PoseObservation> poses;  // frames whose truth has a pose or an angle, for objects with a reference
  MetricsReport report;
  std::vector<std::string> scoring;   // per object whose score is `auto`: "ID: score auto: what it chose"
  std::vector<std::string> warnings;  // templates that alone set an `auto` threshold, thresholds unavailable
};

// Runs the protocol on DATASET (site.yaml, train/, test/, optional references/). Throws
// cbostm::Error naming the dataset for a missing split, or test frames of an object without templates.
[[nodiscard]] Evaluation evaluate_dataset(const std::filesystem::path& dataset, const EvaluationOptions& options = {});

// Writes OUT/predictions.csv, OUT/metrics.json, the report (OUT/report.md and its charts, and
// OUT/misread/ with a `cboscan show` picture of each of the first kMaxMisreadPictures frames read
// wrong) and, when the templates were recorded, OUT/templates/.
inline constexpr std::size_t kMaxMisreadPictures = 40;
void write_evaluation(const std::filesystem::path& out, const Evaluation& evaluation, const ReportContext& context);

}  // namespace cbostm
