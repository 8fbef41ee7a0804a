#include <cbostm/eval/evaluation.hpp>

#include <cbostm/eval/inspection_picture.hpp>
#include <cbostm/match/closest_templates.hpp>

#include <cbostm/core/error.hpp>
#include <cbostm/eval/dataset.hpp>
#include <cbostm/eval/pose_truth.hpp>
#include <cbostm/inspector.hpp>
#include <cbostm/io/depth_image.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/match/load_frame.hpp>
#include <cbostm/match/recorder.hpp>

#include "util/atomic_file.hpp"
#include "util/parallel_for.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <thread>

namespace cbostm {
namespace {

std::string relative_to(const std::filesystem::path& p, const std::filesystem::path& base) {
  return std::filesystem::relative(p, base).generic_string();
}

// Reports items to `progress` one thread at a time.
class ProgressGuard {
 public:
  ProgressGuard(const EvaluationProgress& p, std::string_view phase, std::size_t total) : p_(p) {
    if (p_.begin) p_.begin(phase, total);
  }
  ~ProgressGuard() {
    if (p_.end) p_.end();
  }
  ProgressGuard(const ProgressGuard&) = delete;
  ProgressGuard& operator=(const ProgressGuard&) = delete;
  void item(std::string_view name) {
    if (!p_.item) return;
    const std::lock_guard lock(mutex_);
    p_.item(name);
  }

 private:
  const EvaluationProgress& p_;
  std::mutex mutex_;
};

// A dataset's frame and the sensor pose it is seen from: a PCD's or PLY's VIEWPOINT; for a depth
// image, which carries no pose, the truth sidecar's robot and base_pose with that robot's mount
// (as the patrol takes a sidecar's), and its camera as load_frame finds it.
struct DatasetFrame {
  Frame frame;
  Eigen::Isometry3d W_T_S = Eigen::Isometry3d::Identity();
};

DatasetFrame load_dataset_frame(const std::filesystem::path& file, const Site& site) {
  if (!is_depth_image_path(file)) {
    DatasetFrame f{read_frame(file)};
    f.W_T_S = f.frame.W_T_S;
    return f;
  }
  const auto sidecar = truth_sidecar_of(file);
  const PoseTruth truth = read_pose_truth(sidecar);
  if (truth.robot.empty() || !truth.W_T_R)
    throw Error(fmt::format("{}: a depth image carries no sensor pose: its sidecar {} needs robot: and base_pose:",
                            file.string(), sidecar.filename().string()));
  DatasetFrame f{load_frame(file, DepthInput{}, &site, truth.robot)};
  f.W_T_S = site.sensor_pose(truth.robot, *truth.W_T_R);
  return f;
}

std::vector<Template> record_train_split(const std::filesystem::path& dataset, const Site& site,
                                         const EvaluationOptions& options, unsigned jobs) {
  const auto train = list_split(dataset, "train", site);
  if (train.empty()) throw Error(fmt::format("{}: no frames under train/ and no template store given", dataset.string()));
  std::vector<Template> templates(train.size());
  ProgressGuard progress(options.progress, "recording", train.size());
  util::parallel_for(train.size(), jobs, [&](std::size_t i) {
    const DatasetFrame f = load_dataset_frame(train[i].file, site);
    templates[i] = record_template(f.frame, f.W_T_S, site.object(train[i].object_id), train[i].label, "",
                                   options.recorded_at);
    templates[i].source = relative_to(train[i].file, dataset);
    progress.item(templates[i].source);
  });
  attach_dataset_references(dataset, templates);
  return templates;
}

// OUT/misread/NNN_<object>.png for the first frames read wrong (in the predictions' order); the
// names relative to OUT, one per prediction (empty where none was drawn).
std::vector<std::string> draw_misread_frames(const std::filesystem::path& out, const Evaluation& ev) {
  std::vector<std::string> pictures(ev.predictions.size());
  if (!ev.inspector || !ev.site || ev.dataset.empty()) return pictures;
  const Site& site = *ev.site;
  std::size_t drawn = 0;
  for (std::size_t i = 0; i < ev.predictions.size() && drawn < kMaxMisreadPictures; ++i) {
    const Prediction& p = ev.predictions[i];
    if (p.predicted == p.truth) continue;
    const ObjectMatcher* matcher = ev.inspector->classifier().matcher(p.object);
    if (!matcher) continue;
    const DatasetFrame f = load_dataset_frame(ev.dataset / p.file, site);
    InspectOptions only;
    only.object = p.object;
    const FrameInspection r = ev.inspector->inspect(f.frame, f.W_T_S, only);
    if (r.objects.empty()) continue;
    const std::string name = fmt::format("misread/{:03d}_{}.png", drawn + 1, p.object);
    if (drawn == 0) std::filesystem::create_directories(out / "misread");
    write_inspection_picture(out / name, {.frame = f.frame,
                                          .W_T_S = f.W_T_S,
                                          .object = site.object(p.object),
                                          .inspection = r.objects.front(),
                                          .closest = closest_templates(*matcher, r.objects.front().match),
                                          .title = p.file,
                                          .truth = p.truth,
                                          .scale = {}});
    pictures[i] = name;
    ++drawn;
  }
  return pictures;
}

}  // namespace

Evaluation evaluate_dataset(const std::filesystem::path& dataset, const EvaluationOptions& options) {
  // Shared with the Evaluation, which keeps the inspector that refers to it.
  const auto site_ptr = std::make_shared<const Site>(load_site(dataset / "site.yaml"));
  const Site& site = *site_ptr;
  const unsigned jobs = options.jobs ? options.jobs : std::max(1U, std::thread::hardware_concurrency());
  const auto test = list_split(dataset, "test", site);
  if (test.empty()) throw Error(fmt::format("{}: no frames under test/<object>/<label>/", dataset.string()));

  Evaluation ev;
  ev.dataset = dataset;
  ev.site = site_ptr;
  if (options.templates) {
    TemplateStore store(*options.templates);
    store.refresh(site);
    ev.templates = store.all();
  } else {
    ev.templates = record_train_split(dataset, site, options, jobs);
    ev.recorded = true;
  }
  ev.inspector = std::make_shared<const Inspector>(site, ev.templates);
  const Inspector& inspector = *ev.inspector;
  for (const auto& obj : site.objects) {
    const ObjectMatcher* m = inspector.classifier().matcher(obj.id);
    if (!m) continue;
    if (m->scoring_choice()) ev.scoring.push_back(fmt::format("{}: score auto: {}", obj.id, *m->scoring_choice()));
    if (m->threshold_outlier()) ev.warnings.push_back(*m->threshold_outlier());
    if (m->auto_threshold_unavailable())
      ev.warnings.push_back(
          fmt::format("{}: reject_below auto needs two templates of a label; no rejection there", obj.id));
  }
  for (const auto& item : test)
    if (!inspector.classifier().matcher(item.object_id))
      throw Error(fmt::format("{}: no templates for object {}", dataset.string(), item.object_id));

  ev.predictions.resize(test.size());
  std::vector<std::optional<PoseObservation>> pose_of(test.size());
  {
    ProgressGuard progress(options.progress, "classifying", test.size());
    util::parallel_for(test.size(), jobs, [&](std::size_t i) {
      const ObjectSpec& obj = site.object(test[i].object_id);
      const DatasetFrame f = load_dataset_frame(test[i].file, site);
      // Poses are scored where the truth has one (or an angle); with --sensor-truth they are fitted
      // from the true sensor pose.
      const auto& mine = inspector.classifier().matcher(obj.id)->templates();
      const bool posed = std::any_of(mine.begin(), mine.end(), [](const Template* t) { return !t->reference.empty(); });
      const PoseTruth truth = posed ? read_pose_truth(truth_sidecar_of(test[i].file)) : PoseTruth{};
      InspectOptions how;
      how.object = obj.id;
      if (options.sensor_truth && truth.W_T_S) how.pose_W_T_S = *truth.W_T_S;
      const FrameInspection r = inspector.inspect(f.frame, f.W_T_S, how);
      const ObjectInspection& o = r.objects.front();  // the one object asked for, always classified
      Prediction& p = ev.predictions[i];
      p = {relative_to(test[i].file, dataset), obj.id, obj.model, test[i].label, o.label, o.match.score};
      p.runner_up = o.match.runner_up;
      if (!o.match.runner_up.empty()) p.runner_up_score = o.match.runner_up_score;
      p.threshold = o.match.threshold;
      if (const auto& v = o.match.visibility) {
        p.seen_share = v->seen_share;
        p.hidden_share = v->hidden_share;
      }
      if (posed && !truth.empty()) {
        const PoseEstimate* est = o.pose ? &*o.pose : nullptr;
        // The estimate carries the symmetries ObjectPoser found in its reference when it loaded it.
        PoseObservation seen = score_pose(truth, est, o.pose_reason,
                                          est ? est->symmetries : std::vector<Eigen::Isometry3d>{});
        seen.file = p.file;
        seen.object = obj.id;
        seen.model = obj.model;
        pose_of[i] = std::move(seen);
      }
      progress.item(p.file);
    });
  }
  for (auto& o : pose_of)
    if (o) ev.poses.push_back(std::move(*o));

  std::map<std::string, std::vector<std::string>> label_order;
  for (const auto& obj : site.objects) {
    auto& labels = label_order[obj.model];
    for (const auto& l : obj.labels)
      if (std::find(labels.begin(), labels.end(), l) == labels.end()) labels.push_back(l);
  }
  ev.report = compute_metrics(ev.predictions, label_order);
  ev.report.pose = compute_pose_metrics(ev.poses);
  return ev;
}

void write_evaluation(const std::filesystem::path& out, const Evaluation& ev, const ReportContext& context) {
  if (ev.recorded) {
    const TemplateStore store(out / "templates");
    for (const auto& t : ev.templates) (void)store.add(t);
  }
  write_predictions_csv(out / "predictions.csv", ev.predictions, ev.poses);
  write_file_atomically(out / "metrics.json", metrics_json(ev.report) + "\n");
  ReportDetails details{ev.predictions, draw_misread_frames(out, ev)};
  write_report(out, ev.report, context, details);
}

}  // namespace cbostm
