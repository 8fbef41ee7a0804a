// cboscan synth: a simulated patrol depth camera (Orbbec Astra) that writes labelled datasets,
// preview depth images and patrol streams (docs/simulator.md).
#include "commands.hpp"
#include "progress.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/synth/dataset.hpp>

#include <fmt/core.h>

#include <chrono>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>

namespace cboscan {
namespace {

struct SynthOptions {
  std::string out;
  std::uint64_t seed = 1;
  int train = 10;
  int test = 20;
  std::string scenes = "door,window,extinguisher";
  int robots = 3;
  bool preview = false;
  bool force = false;
  bool quiet = false;
  bool patrol = false;
  double hours = 1.0;
  double visit_seconds = 60.0;
  double changes_per_hour = 2.0;
  std::string sensor_file;
  // Sensor overrides, applied after --sensor.
  std::optional<double> noise_scale, fov_h, fov_v, min_range, max_range;
  std::optional<int> width, height;
  double person_probability = 0.1;
  double clutter_probability = 0.3;
  std::string areas = "standard";
  std::string occluders = "in-area";
  std::string occluder_distance;  // MIN,MAX [m]; line-of-sight only
  std::string train_robots, test_robots;  // comma-separated names
  std::string mount_bias;                 // XYZ_M,RPY_DEG standard deviations
  std::string mount_drift;                // XYZ_M,RPY_DEG over the dataset
};

std::vector<std::string> split_list(const std::string& s, const char* option = "scenes") {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  if (out.empty()) throw cbostm::Error(fmt::format("synth: --{}: empty list", option));
  return out;
}

// "A,B" in metres and degrees (--mount-bias, --mount-drift).
std::pair<double, double> metres_and_degrees(const std::string& text, const char* option) {
  std::istringstream in(text);
  double xyz = 0, rpy = 0;
  char comma = 0;
  if (!(in >> xyz >> comma >> rpy) || comma != ',' || !(in >> std::ws).eof() || xyz < 0 || rpy < 0)
    throw cbostm::Error(fmt::format("synth: --{} '{}': expected XYZ_M,RPY_DEG (two numbers >= 0), e.g. 0.02,2", option, text));
  return {xyz, rpy};
}

cbostm::synth::PoseNoise pose_noise_from(const SynthOptions& o) {
  cbostm::synth::PoseNoise n;
  if (!o.mount_bias.empty()) std::tie(n.extrinsic_xyz, n.extrinsic_rpy_deg) = metres_and_degrees(o.mount_bias, "mount-bias");
  return n;
}

cbostm::synth::SensorModel sensor_from(const SynthOptions& o) {
  cbostm::synth::SensorModel s;
  if (!o.sensor_file.empty()) s = cbostm::synth::load_sensor_model(o.sensor_file);
  if (o.noise_scale) s.noise_scale = *o.noise_scale;
  if (o.fov_h) s.fov_h_deg = *o.fov_h;
  if (o.fov_v) s.fov_v_deg = *o.fov_v;
  if (o.min_range) s.min_range = *o.min_range;
  if (o.max_range) s.max_range = *o.max_range;
  if (o.width) s.width = *o.width;
  if (o.height) s.height = *o.height;
  s.validate();
  return s;
}

cbostm::synth::OccluderOptions occluders_from(const SynthOptions& o) {
  cbostm::synth::OccluderOptions c;
  c.placement = cbostm::synth::occluder_placement_from_string(o.occluders);
  if (!o.occluder_distance.empty()) {
    if (c.placement != cbostm::synth::OccluderPlacement::line_of_sight)
      throw cbostm::Error("synth: --occluder-distance applies to --occluders line-of-sight");
    std::istringstream in(o.occluder_distance);
    char comma = 0;
    if (!(in >> c.min_distance >> comma >> c.max_distance) || comma != ',' || !(in >> std::ws).eof())
      throw cbostm::Error(fmt::format("synth: --occluder-distance '{}': expected MIN,MAX in metres, e.g. 0.2,0.6",
                                      o.occluder_distance));
  }
  c.validate();
  return c;
}

void run(const SynthOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  if (o.patrol) {
    cbostm::synth::PatrolOptions p;
    p.out = o.out;
    p.seed = o.seed;
    p.hours = o.hours;
    p.train = o.train;
    p.scenes = split_list(o.scenes);
    p.robots = o.robots;
    p.noise = pose_noise_from(o);
    if (!o.train_robots.empty() || !o.test_robots.empty() || !o.mount_drift.empty())
      throw cbostm::Error("synth: --train-robots, --test-robots and --mount-drift apply to datasets, not --patrol");
    p.force = o.force;
    p.sensor = sensor_from(o);
    p.visit_seconds = o.visit_seconds;
    p.change_per_hour = o.changes_per_hour;
    p.person_probability = o.person_probability;
    p.clutter_probability = o.clutter_probability;
    p.areas = cbostm::synth::area_style_from_string(o.areas);
    p.occluders = occluders_from(o);
    std::optional<ProgressBar> bar;
    p.progress = progress_bars(bar, o.quiet);
    const auto s = cbostm::synth::write_patrol(p);
    fmt::print("synth: {}: patrol of {} h, {} stream frames, {} template frames, {} state changes, seed {}, {:.1f} s\n",
               o.out, o.hours, s.stream_frames, s.template_frames, s.changes, o.seed, seconds());
    return;
  }
  cbostm::synth::DatasetOptions d;
  d.out = o.out;
  d.seed = o.seed;
  d.train = o.train;
  d.test = o.test;
  d.scenes = split_list(o.scenes);
  d.robots = o.robots;
  d.noise = pose_noise_from(o);
  if (!o.train_robots.empty()) d.train_robots = split_list(o.train_robots, "train-robots");
  if (!o.test_robots.empty()) d.test_robots = split_list(o.test_robots, "test-robots");
  if (!o.mount_drift.empty())
    std::tie(d.mount_drift.xyz, d.mount_drift.rpy_deg) = metres_and_degrees(o.mount_drift, "mount-drift");
  d.preview = o.preview;
  d.force = o.force;
  d.sensor = sensor_from(o);
  d.person_probability = o.person_probability;
  d.clutter_probability = o.clutter_probability;
  d.areas = cbostm::synth::area_style_from_string(o.areas);
  d.occluders = occluders_from(o);
  std::optional<ProgressBar> bar;
  d.progress = progress_bars(bar, o.quiet);
  const auto s = cbostm::synth::write_dataset(d);
  fmt::print("synth: {}: {} objects, {} robots, {} train + {} test frames{}, seed {}, {:.1f} s\n", o.out, s.objects,
             s.robots, s.train_frames, s.test_frames, s.previews ? fmt::format(", {} previews", s.previews) : "",
             o.seed, seconds());
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto o = std::make_shared<SynthOptions>();
  CLI::App* cmd = app.add_subcommand("synth", "Simulate the patrol robots' depth camera and write a labelled dataset");
  cmd->add_option("--out", o->out, "Output directory (must be empty unless --force)")->required();
  cmd->add_option("--seed", o->seed, "Random seed; the same seed gives the same dataset")->capture_default_str();
  cmd->add_option("--train", o->train, "Train frames per object and label")->capture_default_str()->check(CLI::Range(0, 100000));
  cmd->add_option("--test", o->test, "Test frames per object and label")->capture_default_str()->check(CLI::Range(0, 100000));
  cmd->add_option("--scenes", o->scenes, "Comma-separated models: door,window,extinguisher,box,chair")->capture_default_str();
  cmd->add_option("--robots", o->robots, "Robots r1..rN, each with its own sensor-mount bias")
      ->capture_default_str()
      ->check(CLI::Range(1, 99));
  cmd->add_flag("--preview", o->preview, "Also write DIR/preview/<object>_<label>.png depth images");
  cmd->add_flag("--force", o->force, "Write into a non-empty directory");
  cmd->add_flag("--quiet", o->quiet, "No progress on stderr");
  cmd->add_flag("--patrol", o->patrol, "Write a time-ordered patrol stream instead (DIR/stream/, DIR/templates-train/)");
  cmd->add_option("--hours", o->hours, "Patrol: length of the stream in hours")->capture_default_str()->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--visit-seconds", o->visit_seconds, "Patrol: seconds between a robot's inspections")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 86400.0));
  cmd->add_option("--changes-per-hour", o->changes_per_hour, "Patrol: mean state changes per object and hour")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--sensor", o->sensor_file, "YAML file of sensor values (docs/simulator.md)")->check(CLI::ExistingFile);
  cmd->add_option("--noise-scale", o->noise_scale, "Multiply the depth noise (0 = quantisation only)");
  cmd->add_option("--width", o->width, "Image width [px]");
  cmd->add_option("--height", o->height, "Image height [px]");
  cmd->add_option("--fov-h", o->fov_h, "Horizontal field of view [deg]");
  cmd->add_option("--fov-v", o->fov_v, "Vertical field of view [deg]");
  cmd->add_option("--min-range", o->min_range, "Minimum range [m]");
  cmd->add_option("--max-range", o->max_range, "Maximum range [m]");
  cmd->add_option("--people", o->person_probability, "Probability that someone walks through a test frame")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--clutter", o->clutter_probability, "Probability of a box left on the floor near the object")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--areas", o->areas,
                  "Areas of interest: standard (the extinguisher's reaches 0.55 m out) or tight (0.35 m deep, "
                  "drawn around the extinguisher)")
      ->capture_default_str()
      ->check(CLI::IsMember({"standard", "tight"}));
  cmd->add_option("--occluders", o->occluders,
                  "Where an obstructed extinguisher's occluder stands: in-area (against the wall, its front in the "
                  "standard area) or line-of-sight (anywhere between the stop and the object, hiding 20-100 %)")
      ->capture_default_str()
      ->check(CLI::IsMember({"in-area", "line-of-sight"}));
  cmd->add_option("--occluder-distance", o->occluder_distance,
                  "Line-of-sight: MIN,MAX metres from the wall face to the occluder (default 0.2,0.6; up to 1.5)");
  cmd->add_option("--train-robots", o->train_robots,
                  "Comma-separated robots whose frames make train/ (default all): templates from one robot");
  cmd->add_option("--test-robots", o->test_robots, "Comma-separated robots whose frames make test/ (default all)");
  cmd->add_option("--mount-bias", o->mount_bias,
                  "XYZ_M,RPY_DEG: standard deviations of each robot's fixed sensor-mount error (default 0.01,1)");
  cmd->add_option("--mount-drift", o->mount_drift,
                  "XYZ_M,RPY_DEG: how far each robot's mount wanders from the first frame to the last (default none)");
  cmd->callback([o] { run(*o); });
}

}  // namespace cboscan
