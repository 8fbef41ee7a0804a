#pragma once
// Classification metrics per model, as in the dissertation's chapter 5 (eq. 5.1-5.5): a confusion
// matrix, one-vs-rest accuracy, precision, recall and F1 per label, and per model the overall
// accuracy with unweighted (macro) means of the per-label figures. Definitions in docs/metrics.md.
#include <cbostm/eval/pose_metrics.hpp>

#include <cstddef>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace cbostm {

struct Site;

// One classified (or hand-labelled) observation: what it was and what the classifier said.
struct Prediction {
  std::string file, object, model, truth, predicted;
  double score = std::numeric_limits<double>::quiet_NaN();  // NaN = not given
  // What the frame saw of the area (AreaVisibility); NaN where it could not tell. Written, not read.
  double seen_share = std::numeric_limits<double>::quiet_NaN();
  double hidden_share = std::numeric_limits<double>::quiet_NaN();
  // The runner-up label and its score, and the reject threshold in force, where the classifier
  // gave them (an evaluation; not in predictions.csv). For the report's misread frames and scores.
  std::string runner_up = {};
  double runner_up_score = std::numeric_limits<double>::quiet_NaN();
  double threshold = std::numeric_limits<double>::quiet_NaN();
  std::string robot = {};  // whose frame it was (its truth's `robot:`); empty where not known
};

// All fractions in [0, 1].
struct LabelMetrics {
  std::string label;
  double accuracy = 0, precision = 0, recall = 0, f1 = 0;
  std::size_t support = 0;  // number of observations whose truth is this label
};

struct ModelMetrics {
  std::string model;
  std::vector<std::string> labels;                  // report order
  std::vector<std::vector<std::size_t>> confusion;  // [truth][predicted], labels order
  std::size_t support = 0;
  double accuracy = 0, precision = 0, recall = 0, f1 = 0;
  std::vector<LabelMetrics> per_label;  // labels order
};

// The figures of one robot's frames alone, to see whether templates from one robot serve another.
struct RobotMetrics {
  std::string robot;
  std::vector<ModelMetrics> models;  // the models its frames show, in the report's order
};

struct MetricsReport {
  std::vector<ModelMetrics> models;
  // Per robot, in name order; empty unless the predictions name at least two robots.
  std::vector<RobotMetrics> robots;
  std::vector<std::string> warnings;  // every 0/0 reported as 0, by model and label
  // Pose errors per model (compute_pose_metrics), for the models whose test truth carries a pose
  // or an angle; empty when nothing was scored. Filled by the caller (cboscan eval).
  std::vector<ModelPoseMetrics> pose;
};

// The most distinct labels (truth and predicted together) one model may have. The confusion
// matrix and its table grow with the square of it: 256 labels are 65,536 cells (0.5 MB, a table
// about 0.4 MB wide), 5,000 would be 25 M cells. Object states number a handful; more means the
// file is not what it seems. Overridable (`cboscan metrics --max-labels`).
inline constexpr std::size_t kMaxLabelsPerModel = 256;

// label_order: per model, labels in report order (from the site file). Labels seen in the
// predictions but not listed are appended in order of first appearance; listed labels that never
// occur still get a row and a column. Models come in order of first appearance.
// Throws cbostm::Error for a prediction with an empty model, truth or predicted label, and for a
// model with more than max_labels labels, before any matrix is allocated.
[[nodiscard]] MetricsReport compute_metrics(
    const std::vector<Prediction>& predictions,
    const std::map<std::string, std::vector<std::string>>& label_order = {},
    std::size_t max_labels = kMaxLabelsPerModel);

// Per model, the labels of its objects in site order (objects sharing a model are merged).
[[nodiscard]] std::map<std::string, std::vector<std::string>> site_label_order(const Site& site);

// {"models": {"<model>": {"labels", "confusion", "support", "accuracy", "precision", "recall",
// "f1", "per_label": {"<label>": {...}}, "pose_error": {...}}}, "warnings": [...]}; schema in
// docs/metrics.md. "pose_error" only for the models in report.pose.
[[nodiscard]] std::string metrics_json(const MetricsReport& report);

// Plain-text tables for a terminal: per model the confusion matrix and the per-label table, then
// one summary table of all models, then (when report.pose is not empty) the pose errors.
// Percentages with two decimals.
[[nodiscard]] std::string metrics_tables(const MetricsReport& report);

// CSV with a header holding at least model, truth and predicted (any order; file, object and
// score are read when present, other columns ignored). RFC 4180 quoting, CRLF, a UTF-8 BOM and
// blank lines are accepted. Throws cbostm::Error naming the file and line, also for the line where
// a model gets more than max_labels distinct labels.
[[nodiscard]] std::vector<Prediction> read_predictions_csv(const std::filesystem::path& path,
                                                           std::size_t max_labels = kMaxLabelsPerModel);

// Writes the columns file,object,model,truth,predicted,score (NaN score = empty field).
// Atomic: the file appears complete or not at all.
void write_predictions_csv(const std::filesystem::path& path,
                           const std::vector<Prediction>& predictions);
// When a prediction has them, the column robot, then seen_share and hidden_share, follow the score.
// The same, and when `poses` is not empty the columns pose (yes/no), pose_reason, fitness,
// angle_deg, position_error_m, rotation_error_deg, angle_error_deg, from the observation with the
// same file (empty fields for frames without one, and for values that do not apply).
void write_predictions_csv(const std::filesystem::path& path, const std::vector<Prediction>& predictions,
                           const std::vector<PoseObservation>& poses);

}  // namespace cbostm
