// cboscan eval: record templates from train/, classify test/, score per model (chapter 5 tables).
#include "cli_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include <cbostm/error.hpp>
#include <cbostm/atomic_file.hpp>
#include <cbostm/classifier.hpp>
#include <cbostm/dataset.hpp>
#include <cbostm/io.hpp>
#include <cbostm/metrics.hpp>
#include <cbostm/object_pose.hpp>
#include <cbostm/occupancy.hpp>
#include <cbostm/pose_metrics.hpp>
#include <cbostm/pose_truth.hpp>
#include <cbostm/recorder.hpp>
#include <cbostm/report.hpp>

#include <fmt/core.h>

#include <atomic>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

namespace cboscan {
namespace {

struct EvalOptions {
  std::string dataset;
  std::string templates;
  std::string out;
  bool json = false;
  bool sensor_truth = false;
  unsigned jobs = 0;
};

// Runs fn(i) for i in [0, n) on `jobs` threads; the first exception is rethrown here.
template <typename Fn>
void parallel_for(std::size_t n, unsigned jobs, Fn&& fn) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        fn(i);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 1; t < jobs; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

std::string relative_to(const std::filesystem::path& p, const std::filesystem::path& base) {
  return std::filesystem::relative(p, base).generic_string();
}

// Hands each worker an ObjectPoser of its own (a poser caches estimators and is not shared).
class PoserPool {
 public:
  std::unique_ptr<cbostm::ObjectPoser> take() {
    const std::lock_guard lock(mutex_);
    if (free_.empty()) return std::make_unique<cbostm::ObjectPoser>();
    auto p = std::move(free_.back());
    free_.pop_back();
    return p;
  }
  void give(std::unique_ptr<cbostm::ObjectPoser> p) {
    const std::lock_guard lock(mutex_);
    free_.push_back(std::move(p));
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<cbostm::ObjectPoser>> free_;
};

// The objects that have a reference on at least one template: their poses are scored.
std::set<std::string> objects_with_reference(
    const std::map<std::string, std::vector<const cbostm::Template*>>& by_object) {
  std::set<std::string> out;
  for (const auto& [object, templates] : by_object)
    for (const cbostm::Template* t : templates)
      if (!t->reference.empty()) out.insert(object);
  return out;
}

void run(const EvalOptions& o) {
  const std::filesystem::path dataset = o.dataset;
  const cbostm::Site site = cbostm::load_site(dataset / "site.yaml");
  const unsigned jobs = o.jobs ? o.jobs : std::max(1U, std::thread::hardware_concurrency());
  const auto test = cbostm::list_split(dataset, "test", site);
  if (test.empty()) throw cbostm::Error(fmt::format("{}: no frames under test/<object>/<label>/", dataset.string()));

  // Templates: the given store, or recorded from train/ now.
  std::vector<cbostm::Template> templates;
  if (!o.templates.empty()) {
    cbostm::TemplateStore store(o.templates);
    store.refresh(site);
    templates = store.all();
  } else {
    const auto train = cbostm::list_split(dataset, "train", site);
    if (train.empty()) throw cbostm::Error(fmt::format("{}: no frames under train/ and no --templates", dataset.string()));
    templates.resize(train.size());
    const std::string now = utc_now_iso8601();
    ProgressBar bar(train.size(), "recording");
    std::mutex bar_mutex;
    parallel_for(train.size(), jobs, [&](std::size_t i) {
      const cbostm::Frame frame = cbostm::read_frame(train[i].file);
      templates[i] = cbostm::record_template(frame, frame.W_T_S, site.object(train[i].object_id), train[i].label, "", now);
      templates[i].source = relative_to(train[i].file, dataset);
      const std::lock_guard lock(bar_mutex);
      bar.tick(templates[i].source);
    });
    bar.finish();
    cbostm::attach_dataset_references(dataset, templates);
  }

  std::map<std::string, std::vector<const cbostm::Template*>> by_object;
  for (const auto& t : templates) by_object[t.object_id].push_back(&t);
  std::map<std::string, cbostm::ObjectMatcher> matchers;
  for (const auto& obj : site.objects) {
    const auto& m = matchers.emplace(obj.id, cbostm::ObjectMatcher(obj, by_object[obj.id])).first->second;
    if (m.scoring_choice() && !o.json) fmt::print("{}: score auto: {}\n", obj.id, m.scoring_choice()->summary());
    if (m.threshold_outlier()) fmt::print(stderr, "cboscan: warning: {}\n", *m.threshold_outlier());
    if (m.auto_threshold_unavailable())
      fmt::print(stderr, "cboscan: warning: {}: reject_below auto needs two templates of a label; no rejection there\n", obj.id);
  }
  for (const auto& item : test)
    if (by_object[item.object_id].empty())
      throw cbostm::Error(fmt::format("{}: no templates for object {}", dataset.string(), item.object_id));

  // Poses are scored for the objects with a reference, on frames whose truth has a pose or an angle.
  const std::set<std::string> posed = objects_with_reference(by_object);
  PoserPool posers;

  std::vector<cbostm::Prediction> predictions(test.size());
  std::vector<std::optional<cbostm::PoseObservation>> pose_of(test.size());
  ProgressBar bar(test.size(), "classifying");
  std::mutex bar_mutex;
  parallel_for(test.size(), jobs, [&](std::size_t i) {
    const cbostm::ObjectSpec& obj = site.object(test[i].object_id);
    const cbostm::Frame frame = cbostm::read_frame(test[i].file);
    auto c = matchers.at(obj.id).classify(frame, frame.W_T_S);
    // Poses for the objects with a reference: scored where the truth has one, and for a hinge with
    // `angles` they also decide the label, so they run before the prediction is taken.
    std::optional<std::string> pose_reason;
    cbostm::PoseTruth truth;
    if (posed.contains(obj.id)) {
      truth = cbostm::read_pose_truth(cbostm::truth_sidecar_of(test[i].file));
      if (!truth.empty() || obj.label_from_opening()) {
        auto poser = posers.take();
        const Eigen::Isometry3d W_T_S = o.sensor_truth && truth.W_T_S ? *truth.W_T_S : frame.W_T_S;
        pose_reason = poser->attach(c, obj, by_object.at(obj.id), frame, W_T_S);
        posers.give(std::move(poser));
      }
    }
    predictions[i] = {relative_to(test[i].file, dataset), obj.id, obj.model, test[i].label, c.label, c.score};
    if (pose_reason && !truth.empty()) {
      const cbostm::PoseEstimate* est = c.pose ? &*c.pose : nullptr;
      // The estimate carries the symmetries ObjectPoser found in its reference when it loaded it.
      cbostm::PoseObservation p = cbostm::score_pose(truth, est, *pose_reason, est ? est->symmetries
                                                                                 : std::vector<Eigen::Isometry3d>{});
      p.file = predictions[i].file;
      p.object = obj.id;
      p.model = obj.model;
      pose_of[i] = std::move(p);
    }
    const std::lock_guard lock(bar_mutex);
    bar.tick(predictions[i].file);
  });
  bar.finish();
  std::vector<cbostm::PoseObservation> poses;
  for (auto& o : pose_of)
    if (o) poses.push_back(std::move(*o));

  std::map<std::string, std::vector<std::string>> label_order;
  for (const auto& obj : site.objects) {
    auto& labels = label_order[obj.model];
    for (const auto& l : obj.labels)
      if (std::find(labels.begin(), labels.end(), l) == labels.end()) labels.push_back(l);
  }
  cbostm::MetricsReport report = cbostm::compute_metrics(predictions, label_order);
  report.pose = cbostm::compute_pose_metrics(poses);
  for (const auto& w : report.warnings) fmt::print(stderr, "cboscan: warning: {}\n", w);
  if (o.json) {
    fmt::print("{}\n", cbostm::metrics_json(report));
  } else {
    fmt::print("{} templates, {} test frames\n\n{}", templates.size(), test.size(), cbostm::metrics_tables(report));
  }
  if (!o.out.empty()) {
    const std::filesystem::path out = o.out;
    if (o.templates.empty()) {
      const cbostm::TemplateStore store(out / "templates");
      for (const auto& t : templates) (void)store.add(t);
    }
    cbostm::write_predictions_csv(out / "predictions.csv", predictions, poses);
    cbostm::write_file_atomically(out / "metrics.json", cbostm::metrics_json(report) + "\n");
    cbostm::write_report(out, report, {"cbostm evaluation", dataset.string(), "cboscan eval " + o.dataset, utc_now_iso8601()});
    if (!o.json) fmt::print("\nwrote {}/predictions.csv, metrics.json, report.md\n", out.string());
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
  cmd->add_option("--jobs", opts->jobs, "Worker threads (default: all cores)");
  cmd->callback([opts] { run(*opts); });
}

}  // namespace cboscan
