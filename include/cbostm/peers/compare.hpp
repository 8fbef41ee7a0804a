#pragma once
// cbostm against its peers on one dataset's train/test split (docs/peers.md): every method learns
// from DATASET/train only and is scored on DATASET/test, per model, with the chapter 5 metrics.
//   cbostm    templates recorded from train, spatial template matching (as `cboscan eval`)
//   esf-nn    PCL's ESF descriptor of the cropped area, nearest training frame of the object
//   pointnet  PointNet classification per object on the cropped area (when built with libtorch)
#include <cbostm/core/progress.hpp>
#include <cbostm/eval/metrics.hpp>
#include <cbostm/peers/esf.hpp>
#include <cbostm/peers/pointnet.hpp>

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace cbostm::peers {

struct PeerOptions {
  bool pointnet = true;  // run PointNet when this build has libtorch
  PointNetOptions pointnet_options;
  HistogramDistance esf_distance = HistogramDistance::chi_square;
  // Test frames whose label has no training frame of its object (the extinguisher's `obstructed`,
  // which cbostm infers by elimination) are left out for every method, as the seed did (sec. 5.2).
  bool skip_untrained_labels = true;
  // Progress lines ("training pointnet door_101: 50 crops"), e.g. to stderr; may be empty.
  std::function<void(const std::string&)> log;
  // Each frame read ("training"), then each test frame classified by every method ("classifying").
  Progress progress;
};

struct MethodResult {
  std::string method;                      // cbostm | esf-nn | pointnet
  std::vector<Prediction> predictions;     // test frames in list_split order
  std::vector<double> frame_seconds;       // per test frame: loaded frame -> label, one thread
  double train_seconds = 0.0;              // learning from the train split (excludes reading it)
  MetricsReport metrics;
};

struct PeerComparison {
  std::filesystem::path dataset;
  std::vector<MethodResult> methods;  // cbostm first
  std::size_t train_frames = 0;
  std::size_t test_frames = 0;        // scored
  std::size_t skipped_frames = 0;     // test frames left out (skip_untrained_labels)
  std::vector<std::string> notes;     // e.g. why PointNet did not run
};

// Reads DATASET/site.yaml, train/ and test/ and runs every method. Throws cbostm::Error for a
// dataset without train or test frames, or an object with test frames and no training frame.
[[nodiscard]] PeerComparison compare_peers(const std::filesystem::path& dataset, const PeerOptions& options = {});

// Per model, accuracy / precision / recall / F1 (%) of every method side by side (the layout of
// the seed's table 5.16), then the time per frame and for training.
[[nodiscard]] std::string peers_table(const PeerComparison& c);
// The same as Markdown, for docs/peers.md and DIR/peers.md.
[[nodiscard]] std::string peers_markdown(const PeerComparison& c);
// {"dataset", "train_frames", "test_frames", "skipped_frames", "notes",
//  "methods": {"<method>": {"frame_ms": {"median", "p90", "mean"}, "train_s", "metrics": <metrics_json>}}}
[[nodiscard]] std::string peers_json(const PeerComparison& c);

// Writes OUT/peers.md (the table and each method's metrics), OUT/peers.json and
// OUT/predictions-<method>.csv; `dataset` is named in peers.md.
void write_peer_report(const std::filesystem::path& out, const PeerComparison& c, const std::string& dataset);

}  // namespace cbostm::peers
