#include <cbostm/eval/evaluation.hpp>

#include <cbostm/eval/inspection_picture.hpp>
#include <cbostm/match/closest_templates.hpp>

#include <cbostm/core/error.hpp>
#include <cbostm/eval/dataset.hpp>
#include <cbostm/eval/pose_truth.hpp>
#include <cbostm/eval/registration_metrics.hpp>
#include <cbostm/inspector.hpp>
#include <cbostm/io/depth_image.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/match/load_frame.hpp>
#include <cbostm/match/recorder.hpp>

#include "util/atomic_file.hpp"
#include "util/parallel_for.hpp"

#include <fmt/core.h>

#include <cmath>

#include <algorithm>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>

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

// Position [m] and rotation [deg] of the motion from `truth` to `estimate`.
std::pair<double, double> pose_error(const Eigen::Isometry3d& truth, const Eigen::Isometry3d& estimate) {
  const Eigen::Isometry3d d = truth.inverse() * estimate;
  return {(estimate.translation() - truth.translation()).norm(), Eigen::AngleAxisd(d.linear()).angle() * 180.0 / M_PI};
}

// Templates recorded from train/ and, with register_frames, each object's static reference (built
// from its train frames, which are then recorded corrected) and where that reference sits against
// the truth (the mean of corrected * true^-1 over the frames with a true sensor pose).
struct RecordedSplit {
  std::vector<Template> templates;
  std::map<std::string, std::shared_ptr<const StaticRegistration>> registration;
  std::map<std::string, Eigen::Isometry3d> reference_offset;
};

RecordedSplit record_train_split(const std::filesystem::path& dataset, const Site& site,
                                 const EvaluationOptions& options, unsigned jobs) {
  const auto train = list_split(dataset, "train", site);
  if (train.empty()) throw Error(fmt::format("{}: no frames under train/ and no template store given", dataset.string()));
  RecordedSplit out;
  std::vector<Eigen::Isometry3d> correction(train.size(), Eigen::Isometry3d::Identity());
  if (options.register_frames) {
    std::vector<std::string> objects;
    std::map<std::string, std::vector<std::size_t>> frames_of;
    for (std::size_t i = 0; i < train.size(); ++i) {
      if (!frames_of.count(train[i].object_id)) objects.push_back(train[i].object_id);
      frames_of[train[i].object_id].push_back(i);
    }
    std::vector<std::shared_ptr<const StaticRegistration>> made(objects.size());
    std::vector<std::optional<Eigen::Isometry3d>> offset(objects.size());
    ProgressGuard progress(options.progress, "static references", train.size());
    util::parallel_for(objects.size(), jobs, [&](std::size_t k) {
      const ObjectSpec& object = site.object(objects[k]);
      const std::vector<std::size_t>& mine = frames_of[objects[k]];
      StaticReferenceBuilder builder(object.area, options.registration);
      std::vector<Eigen::Isometry3d> believed;
      for (std::size_t i : mine) {
        const DatasetFrame f = load_dataset_frame(train[i].file, site);
        builder.add(f.frame, f.W_T_S);
        believed.push_back(f.W_T_S);
        progress.item(relative_to(train[i].file, dataset));
      }
      std::vector<Eigen::Isometry3d> corr;
      StaticReference ref = builder.build(&corr);
      std::vector<Eigen::Isometry3d> errors;
      for (std::size_t j = 0; j < mine.size(); ++j) {
        correction[mine[j]] = corr[j];
        const PoseTruth truth = read_pose_truth(truth_sidecar_of(train[mine[j]].file));
        if (truth.W_T_S && !ref.empty())
          errors.push_back(corr[j] * believed[j] * truth.W_T_S->inverse());
      }
      if (!errors.empty()) offset[k] = mean_motion(errors);
      made[k] = std::make_shared<const StaticRegistration>(object.area, std::move(ref), options.registration);
    });
    for (std::size_t k = 0; k < objects.size(); ++k) {
      out.registration[objects[k]] = made[k];
      if (offset[k]) out.reference_offset[objects[k]] = *offset[k];
    }
  }
  out.templates.resize(train.size());
  ProgressGuard progress(options.progress, "recording", train.size());
  util::parallel_for(train.size(), jobs, [&](std::size_t i) {
    const DatasetFrame f = load_dataset_frame(train[i].file, site);
    out.templates[i] = record_template(f.frame, correction[i] * f.W_T_S, site.object(train[i].object_id),
                                       train[i].label, "", options.recorded_at);
    out.templates[i].source = relative_to(train[i].file, dataset);
    progress.item(out.templates[i].source);
  });
  attach_dataset_references(dataset, out.templates);
  return out;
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
    const auto corrected = ev.registered_W_T_S.find(p.file);
    const Eigen::Isometry3d W_T_S = corrected != ev.registered_W_T_S.end() ? corrected->second : f.W_T_S;
    const FrameInspection r = ev.inspector->inspect(f.frame, W_T_S, only);
    if (r.objects.empty()) continue;
    const std::string name = fmt::format("misread/{:03d}_{}.png", drawn + 1, p.object);
    if (drawn == 0) std::filesystem::create_directories(out / "misread");
    write_inspection_picture(out / name, {.frame = f.frame,
                                          .W_T_S = W_T_S,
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
  if (options.register_frames && options.templates)
    throw Error(fmt::format("{}: registering frames needs the templates recorded from train/ (with their static "
                            "references), not a store given",
                            dataset.string()));
  RecordedSplit recorded;
  if (options.templates) {
    TemplateStore store(*options.templates);
    store.refresh(site);
    ev.templates = store.all();
  } else {
    recorded = record_train_split(dataset, site, options, jobs);
    ev.templates = std::move(recorded.templates);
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
  std::vector<std::optional<RegistrationObservation>> registration_of(test.size());
  // Registration goes first, robot by robot in the order the frames were taken, each robot's
  // mount estimate from its earlier frames standing where a frame's static part says little.
  std::vector<std::optional<FrameRegistration>> registered(test.size());
  if (!recorded.registration.empty()) {
    std::map<std::string, std::vector<std::size_t>> frames_of_robot;
    for (std::size_t i = 0; i < test.size(); ++i) {
      if (!recorded.registration.count(test[i].object_id)) continue;
      frames_of_robot[read_pose_truth(truth_sidecar_of(test[i].file)).robot].push_back(i);
    }
    std::vector<std::vector<std::size_t>*> robots;
    for (auto& [robot, frames] : frames_of_robot) {
      std::sort(frames.begin(), frames.end(),
                [&](std::size_t a, std::size_t b) { return test[a].file.filename() < test[b].file.filename(); });
      robots.push_back(&frames);
    }
    ProgressGuard progress(options.progress, "registering", test.size());
    util::parallel_for(robots.size(), jobs, [&](std::size_t k) {
      MountBiasEstimator mount(options.registration);
      for (std::size_t i : *robots[k]) {
        const DatasetFrame f = load_dataset_frame(test[i].file, site);
        const MountPrior prior = mount.prior();
        FrameRegistration fr =
            recorded.registration.at(test[i].object_id)->register_frame(f.frame, f.W_T_S, &prior);
        mount.add(fr, f.W_T_S);
        registered[i] = std::move(fr);
        progress.item(relative_to(test[i].file, dataset));
      }
    });
  }

  {
    ProgressGuard progress(options.progress, "classifying", test.size());
    util::parallel_for(test.size(), jobs, [&](std::size_t i) {
      const ObjectSpec& obj = site.object(test[i].object_id);
      const DatasetFrame f = load_dataset_frame(test[i].file, site);
      // Poses are scored where the truth has one (or an angle); with --sensor-truth they are fitted
      // from the true sensor pose.
      const auto& mine = inspector.classifier().matcher(obj.id)->templates();
      const bool posed = std::any_of(mine.begin(), mine.end(), [](const Template* t) { return !t->reference.empty(); });
      // The sidecar names the robot (per-robot figures) and, for objects with a reference, the pose.
      const PoseTruth truth = read_pose_truth(truth_sidecar_of(test[i].file));
      InspectOptions how;
      how.object = obj.id;
      if (options.sensor_truth && truth.W_T_S) how.pose_W_T_S = *truth.W_T_S;
      Eigen::Isometry3d W_T_S = f.W_T_S;
      if (registered[i]) {
        const FrameRegistration& fr = *registered[i];
        W_T_S = fr.W_T_S;
        RegistrationObservation seen;
        seen.file = relative_to(test[i].file, dataset);
        seen.object = obj.id;
        seen.robot = truth.robot;
        seen.applied = fr.applied;
        seen.reason = fr.reason;
        seen.fitness = fr.fitness;
        seen.fixed_directions = fr.fixed_directions;
        if (truth.W_T_S) {
          std::tie(seen.position_before, seen.rotation_before_deg) = pose_error(*truth.W_T_S, f.W_T_S);
          std::tie(seen.position_after, seen.rotation_after_deg) = pose_error(*truth.W_T_S, W_T_S);
          if (const auto E = recorded.reference_offset.find(obj.id); E != recorded.reference_offset.end()) {
            const Eigen::Isometry3d where = E->second * *truth.W_T_S;
            std::tie(seen.position_before_ref, seen.rotation_before_ref_deg) = pose_error(where, f.W_T_S);
            std::tie(seen.position_after_ref, seen.rotation_after_ref_deg) = pose_error(where, W_T_S);
          }
        }
        registration_of[i] = std::move(seen);
      }
      const FrameInspection r = inspector.inspect(f.frame, W_T_S, how);
      const ObjectInspection& o = r.objects.front();  // the one object asked for, always classified
      Prediction& p = ev.predictions[i];
      p = {relative_to(test[i].file, dataset), obj.id, obj.model, test[i].label, o.label, o.match.score};
      p.robot = truth.robot;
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
  for (std::size_t i = 0; i < test.size(); ++i)
    if (registered[i] && registered[i]->applied) ev.registered_W_T_S[ev.predictions[i].file] = registered[i]->W_T_S;
  for (auto& o : registration_of)
    if (o) ev.registrations.push_back(std::move(*o));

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
  if (!ev.registrations.empty()) write_registration_csv(out / "registration.csv", ev.registrations);
  write_file_atomically(out / "metrics.json", metrics_json(ev.report) + "\n");
  ReportDetails details{ev.predictions, draw_misread_frames(out, ev)};
  write_report(out, ev.report, context, details);
}

}  // namespace cbostm
