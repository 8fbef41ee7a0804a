// One pass over train/ to teach every method, one over test/ to classify each frame with each.
#include <cbostm/peers/compare.hpp>

#include <cbostm/inspector.hpp>
#include <cbostm/eval/dataset.hpp>
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/match/recorder.hpp>
#include <cbostm/match/site.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <optional>
#include <set>

namespace cbostm::peers {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A crop kept for PointNet training: at most this many sampled points per frame, which is plenty
// for resampling `points` of them every epoch and bounds memory on large datasets.
constexpr std::size_t kKeptPerPoint = 8;

// What one object learns from its training frames.
struct ObjectPeers {
  std::vector<Template> templates;
  NearestNeighbour esf;
  std::vector<std::vector<Eigen::Vector3f>> crops;  // normalised, for PointNet
  std::vector<std::size_t> crop_labels;             // index into trained_labels
  std::vector<std::string> trained_labels;          // labels with training frames, in site order
  std::optional<PointNetClassifier> pointnet;

  explicit ObjectPeers(HistogramDistance d) : esf(d) {}
};

std::string dataset_relative(const std::filesystem::path& p, const std::filesystem::path& base) {
  return std::filesystem::relative(p, base).generic_string();
}

}  // namespace

PeerComparison compare_peers(const std::filesystem::path& dataset, const PeerOptions& options) {
  auto log = [&](const std::string& s) {
    if (options.log) options.log(s);
  };
  const Site site = load_site(dataset / "site.yaml");
  const auto train = list_split(dataset, "train", site);
  const auto test_all = list_split(dataset, "test", site);
  if (train.empty()) throw Error(fmt::format("{}: no frames under train/<object>/<label>/", dataset.string()));
  if (test_all.empty()) throw Error(fmt::format("{}: no frames under test/<object>/<label>/", dataset.string()));

  PeerComparison out;
  out.dataset = dataset;
  const bool with_pointnet = options.pointnet && pointnet_available();
  if (options.pointnet && !with_pointnet) out.notes.push_back("pointnet: not run, this cbostm was built without libtorch");
  MethodResult cbo{"cbostm", {}, {}, 0.0, {}};
  MethodResult esf{"esf-nn", {}, {}, 0.0, {}};
  MethodResult pn{"pointnet", {}, {}, 0.0, {}};

  // Train split: templates, ESF references and PointNet crops per object.
  std::map<std::string, ObjectPeers> peers;
  for (const auto& o : site.objects) peers.emplace(o.id, ObjectPeers(options.esf_distance));
  std::mt19937_64 keep_rng(options.pointnet_options.seed);
  const std::size_t keep = kKeptPerPoint * static_cast<std::size_t>(std::max(1, options.pointnet_options.points));
  log(fmt::format("reading {} training frames", train.size()));
  options.progress.begin_phase("training", train.size());
  for (const auto& item : train) {
    options.progress.done(dataset_relative(item.file, dataset));
    const ObjectSpec& obj = site.object(item.object_id);
    ObjectPeers& p = peers.at(obj.id);
    const Frame frame = read_frame(item.file);
    auto t0 = Clock::now();
    p.templates.push_back(record_template(frame, frame.W_T_S, obj, item.label, "", "1970-01-01T00:00:00Z"));
    p.templates.back().source = dataset_relative(item.file, dataset);
    cbo.train_seconds += seconds_since(t0);
    t0 = Clock::now();
    const auto crop = crop_to_area(frame.points, frame.W_T_S, obj.area);
    p.esf.add(esf_descriptor(crop), item.label);
    esf.train_seconds += seconds_since(t0);
    if (with_pointnet) {
      t0 = Clock::now();
      auto normalised = normalise_to_area(crop, obj.area);
      if (normalised.size() > keep) normalised = sample_points(normalised, keep, keep_rng);
      p.crops.push_back(std::move(normalised));
      p.crop_labels.push_back(0);  // set below, once the trained labels are known
      pn.train_seconds += seconds_since(t0);
    }
  }
  options.progress.end_phase();
  for (const auto& o : site.objects) {
    ObjectPeers& p = peers.at(o.id);
    attach_dataset_references(dataset, p.templates);
    std::set<std::string> seen;
    for (const auto& t : p.templates) seen.insert(t.label);
    for (const auto& l : o.labels)
      if (seen.count(l)) p.trained_labels.push_back(l);
    if (!with_pointnet || p.crops.empty()) continue;
    for (std::size_t i = 0; i < p.templates.size(); ++i) {
      const auto it = std::find(p.trained_labels.begin(), p.trained_labels.end(), p.templates[i].label);
      p.crop_labels[i] = static_cast<std::size_t>(it - p.trained_labels.begin());
    }
    if (p.trained_labels.size() < 2) {
      out.notes.push_back(fmt::format("pointnet: {} has training frames of one label only; it predicts that label", o.id));
      continue;
    }
    log(fmt::format("training pointnet for {}: {} crops, {} labels, {} epochs", o.id, p.crops.size(),
                    p.trained_labels.size(), options.pointnet_options.epochs));
    p.pointnet.emplace(p.trained_labels, options.pointnet_options);
    const auto report = p.pointnet->train(p.crops, p.crop_labels);
    pn.train_seconds += report.seconds;
    log(fmt::format("  {:.1f} s, last loss {:.4f}, train accuracy {:.1f} %", report.seconds,
                    report.epoch_loss.empty() ? 0.0 : report.epoch_loss.back(), 100.0 * report.train_accuracy));
    p.crops.clear();
  }
  out.train_frames = train.size();

  // cbostm itself, as `cboscan classify` answers: the site's score and reject rule, and a hinged
  // object's label from its opening.
  std::vector<Template> all_templates;
  for (const auto& o : site.objects)
    for (const auto& t : peers.at(o.id).templates) all_templates.push_back(t);
  const Inspector inspector(site, std::move(all_templates));

  // Test split: each frame through each method, timed from the loaded frame to the label.
  log(fmt::format("classifying {} test frames", test_all.size()));
  options.progress.begin_phase("classifying", test_all.size());
  for (const auto& item : test_all) {
    options.progress.done(dataset_relative(item.file, dataset));
    const ObjectSpec& obj = site.object(item.object_id);
    ObjectPeers& p = peers.at(obj.id);
    if (p.templates.empty())
      throw Error(fmt::format("{}: test frames of {} but no training frame of it", dataset.string(), obj.id));
    if (options.skip_untrained_labels &&
        std::find(p.trained_labels.begin(), p.trained_labels.end(), item.label) == p.trained_labels.end()) {
      ++out.skipped_frames;
      continue;
    }
    const Frame frame = read_frame(item.file);
    const std::string file = dataset_relative(item.file, dataset);

    auto t0 = Clock::now();
    InspectOptions only;
    only.object = obj.id;
    const FrameInspection r = inspector.inspect(frame, frame.W_T_S, only);
    cbo.frame_seconds.push_back(seconds_since(t0));
    const ObjectInspection& c = r.objects.front();
    cbo.predictions.push_back({file, obj.id, obj.model, item.label, c.label, c.match.score});

    t0 = Clock::now();
    const auto crop = crop_to_area(frame.points, frame.W_T_S, obj.area);
    const auto m = p.esf.nearest(esf_descriptor(crop));
    esf.frame_seconds.push_back(seconds_since(t0));
    esf.predictions.push_back({file, obj.id, obj.model, item.label, m.label, m.distance});

    if (with_pointnet) {
      t0 = Clock::now();
      std::string label = p.trained_labels.front();
      if (p.pointnet) {
        const auto crop_pn = crop_to_area(frame.points, frame.W_T_S, obj.area);
        label = p.trained_labels[p.pointnet->predict(normalise_to_area(crop_pn, obj.area))];
      }
      pn.frame_seconds.push_back(seconds_since(t0));
      pn.predictions.push_back({file, obj.id, obj.model, item.label, label, std::numeric_limits<double>::quiet_NaN()});
    }
  }
  options.progress.end_phase();
  out.test_frames = cbo.predictions.size();
  if (out.test_frames == 0) throw Error(fmt::format("{}: every test frame was left out", dataset.string()));
  if (out.skipped_frames > 0)
    out.notes.push_back(fmt::format("{} test frames left out for every method: their label has no training frame "
                                    "(cbostm infers it by elimination, the peers cannot)",
                                    out.skipped_frames));

  // Labels in site order, restricted to those some method could learn; a prediction outside them
  // (cbostm's on_reject label) is appended by compute_metrics and counts against it.
  std::map<std::string, std::vector<std::string>> order;
  for (const auto& o : site.objects) {
    auto& labels = order[o.model];
    for (const auto& l : peers.at(o.id).trained_labels)
      if (std::find(labels.begin(), labels.end(), l) == labels.end()) labels.push_back(l);
  }
  out.methods.push_back(std::move(cbo));
  out.methods.push_back(std::move(esf));
  if (with_pointnet) out.methods.push_back(std::move(pn));
  for (auto& method : out.methods) method.metrics = compute_metrics(method.predictions, order);
  return out;
}

}  // namespace cbostm::peers
