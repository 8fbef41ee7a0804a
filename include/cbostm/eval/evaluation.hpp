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
#include <cbostm/pose/static_registration.hpp>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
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
  // Align every frame to its area's static surroundings before the crop (static_registration.hpp):
  // a reference per object built from its train frames, the train frames recorded corrected, and
  // each test frame corrected (or left as it is, and said why). Needs templates recorded here.
  bool register_frames = false;
  RegistrationOptions registration;
  EvaluationProgress progress;
};

// One test frame's registration, and the error of its sensor pose before and after against the
// truth's (sensor_pose; NaN without one). `_ref`: against the truth moved by the mean error of the
// frames the reference was built from (the recording robot's own mount and localisation error,
// which its templates share): what registration can reach.
struct RegistrationObservation {
  std::string file, object, robot;
  bool applied = false;
  std::string reason;
  double fitness = 0.0;
  int fixed_directions = 0;
  double position_before = std::numeric_limits<double>::quiet_NaN();  // [m]
  double rotation_before_deg = std::numeric_limits<double>::quiet_NaN();
  double position_after = std::numeric_limits<double>::quiet_NaN();
  double rotation_after_deg = std::numeric_limits<double>::quiet_NaN();
  double position_before_ref = std::numeric_limits<double>::quiet_NaN();
  double rotation_before_ref_deg = std::numeric_limits<double>::quiet_NaN();
  double position_after_ref = std::numeric_limits<double>::quiet_NaN();
  double rotation_after_ref_deg = std::numeric_limits<double>::quiet_NaN();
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
  std::vector<RegistrationObservation> registrations;  // with register_frames, one per test frame
  std::map<std::string, Eigen::Isometry3d> registered_W_T_S;  // by prediction file: the corrected pose used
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
