#pragma once
// Labelled datasets from the simulated building, in the layout `cboscan eval` scores:
//   DIR/site.yaml
//   DIR/train/<object>/<label>/<robot>_<n>.pcd  + <robot>_<n>.truth.yaml beside each frame
//   DIR/test/<object>/<label>/<robot>_<n>.pcd   + truth
//   DIR/synth.yaml                              how it was made (seed, counts, true robot mounts)
//   DIR/references/<object>.pcd                 a model (points, outward normals in O; VIEWPOINT =
//                                               W_T_O) of each object that has one, for poses
//   DIR/preview/<object>_<label>.png            with `preview`: one depth image per state
// and patrol streams for the semantic map: time-ordered visits of the robots to the objects whose
// states change at known times.
#include <cbostm/core/progress.hpp>
#include <cbostm/synth/mount_drift.hpp>
#include <cbostm/synth/sensor_model.hpp>
#include <cbostm/viz/depth_colour.hpp>
#include <cbostm/synth/world.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cbostm::synth {

struct DatasetOptions {
  std::filesystem::path out;
  std::uint64_t seed = 1;  // the whole dataset follows from it
  int train = 10;          // frames per object and label (none for `obstructed`)
  int test = 20;
  std::vector<std::string> scenes = {"door", "window", "extinguisher"};  // models, see standard_world
  int robots = 3;          // frames of each label are spread evenly over r1..rN
  // The robots whose frames make each split (names r1..rN; empty = all of them): templates from
  // one robot and tests from the others (`--train-robots r1 --test-robots r2,r3`).
  std::vector<std::string> train_robots, test_robots;
  MountDrift mount_drift;  // none by default; noise.extrinsic_* set the fixed bias
  bool preview = false;
  viz::DepthColourScale preview_scale;  // one colour per depth over the whole dataset (0.5-8 m)
  bool force = false;      // write into a directory that is not empty
  SensorModel sensor;
  PoseNoise noise;
  double person_probability = 0.1;   // test frames with someone walking by
  double clutter_probability = 0.3;  // frames with a box left on the floor nearby
  double start_stamp = 1765540800.0;  // [s since epoch] of the first frame; 2 s between frames
  AreaStyle areas = AreaStyle::standard;  // the areas site.yaml gets (world.hpp)
  OccluderOptions occluders;              // where obstructed frames' occluders stand (occlusion.hpp)
  Progress progress;                      // phases "train", "test", "preview"; each frame written
};

struct DatasetSummary {
  std::size_t train_frames = 0;
  std::size_t test_frames = 0;
  std::size_t previews = 0;
  std::size_t objects = 0;
  int robots = 0;
};

// Writes the dataset. Throws cbostm::Error (naming the path) for a non-empty `out` without
// `force`, bad options, or a file that cannot be written; every file is written atomically.
DatasetSummary write_dataset(const DatasetOptions& options);

struct PatrolOptions {
  std::filesystem::path out;
  std::uint64_t seed = 1;
  double hours = 1.0;        // length of the stream
  int train = 10;            // frames per label in DIR/templates-train/ (for recording templates)
  std::vector<std::string> scenes = {"door", "window", "extinguisher"};
  int robots = 3;
  bool force = false;
  SensorModel sensor;
  PoseNoise noise;
  double visit_seconds = 60.0;   // a robot inspects one object this often
  double change_per_hour = 2.0;  // mean state changes per object and hour
  double person_probability = 0.1;
  double clutter_probability = 0.3;
  double start_stamp = 1765540800.0;
  AreaStyle areas = AreaStyle::standard;
  OccluderOptions occluders;
  Progress progress;  // phases "templates", "stream"; each frame written
};

struct PatrolSummary {
  std::size_t template_frames = 0;
  std::size_t stream_frames = 0;
  std::size_t changes = 0;
};

// Writes DIR/site.yaml, DIR/references/<object>.pcd, DIR/templates-train/<object>/<label>/*.pcd (+ truth), the stream
// DIR/stream/<robot>/<stamp>.pcd (+ truth) in time order, and DIR/stream/changes.yaml listing each
// state change (time, object, from, to). Robots take the objects in turns, each starting at a
// different one.
PatrolSummary write_patrol(const PatrolOptions& options);

}  // namespace cbostm::synth
