#include "patrol_scene.hpp"

#include "test_frames.hpp"

#include <cbostm/io/frame_io.hpp>
#include <cbostm/match/recorder.hpp>

#include <fmt/core.h>

#include <fstream>
#include <random>

namespace cbostm::test {

const char* const kPatrolSite = R"(robots:
  r1: { sensor: { xyz: [0.1, 0.0, 1.0], rpy: [-90, 0, -90] } }
  r2: { sensor: { xyz: [0.1, 0.0, 1.0], rpy: [-90, 0, -90] } }
objects:
  - id: ext_1
    model: extinguisher
    area: { center: [2.85, 0.0, 0.8], size: [0.6, 0.6, 1.2] }
    grid: [7, 5, 10]
    labels: [present, missing, obstructed]
    reject_below: auto
    on_reject: obstructed
    expect: { state: present, confirm: 2 }
  - id: door_1
    model: door
    area: { center: [2.65, -1.8, 1.0], size: [0.9, 1.0, 1.9] }
    grid: [7, 5, 10]
    labels: [closed, open_90]
    states: { open_90: open }
    expect: { state: closed, during: ["20:00-07:00"], confirm: 2 }
)";

namespace {

std::vector<Box> scene(const std::string& object, const std::string& label) {
  std::vector<Box> boxes = {{{3.0, -3.5, 0.0}, {3.1, 3.0, 3.0}}, {{-1, -3.5, -0.1}, {4, 3, 0.0}}};
  if (object == "ext_1") {
    if (label == "present") boxes.push_back({{2.84, -0.08, 0.45}, {3.0, 0.08, 1.05}});
    if (label == "obstructed") boxes.push_back({{2.6, -0.35, 0.0}, {2.95, 0.35, 0.9}});
  } else {
    if (label == "closed") boxes.push_back({{2.93, -2.2, 0.0}, {2.99, -1.4, 1.9}});
    if (label == "open_90") boxes.push_back({{2.25, -1.46, 0.0}, {2.99, -1.40, 1.9}});
  }
  return boxes;
}

}  // namespace

Frame patrol_frame(const std::string& object, const std::string& label, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> cm(0.0, 0.02);
  Camera cam;
  cam.width = 320;
  cam.height = 240;
  cam.fx = cam.fy = 277.1;
  const bool ext = object == "ext_1";
  const Eigen::Vector3d eye(0.8 + cm(rng), (ext ? 0.6 : -1.2) + cm(rng), 1.0);
  const Eigen::Vector3d target(3.0, (ext ? 0.7 : -1.8) + cm(rng), ext ? 0.8 : 1.0);
  return render_boxes(scene(object, label), look_at(eye, target), cam, seed);
}

void record_patrol_templates(const Site& site, const std::filesystem::path& store_dir, int per_label) {
  const TemplateStore store(store_dir);
  std::uint64_t seed = 1000;
  for (const std::string object : {"ext_1", "door_1"}) {
    const ObjectSpec& spec = site.object(object);
    for (const auto& label : spec.labels) {
      if (label == "obstructed") continue;  // inferred by elimination
      for (int i = 0; i < per_label; ++i) {
        const Frame f = patrol_frame(object, label, seed++);
        (void)store.add(record_template(f, f.W_T_S, spec, label, "r1", "2026-01-05T11:00:00Z"));
      }
    }
  }
}

std::vector<PatrolVisit> patrol_timeline(int visits) {
  std::vector<PatrolVisit> out;
  for (int i = 0; i < visits; ++i) {
    const double t = kPatrolStart + 300.0 * i;
    const double h = (t - kPatrolStart) / 3600.0;
    PatrolVisit v{t, i % 2 == 0 ? "ext_1" : "door_1", "", (i / 2) % 2 == 0 ? "r1" : "r2"};
    if (v.object == "ext_1") {
      v.label = "present";
      if (h >= 2.0 && h < 4.0) v.label = "missing";
      if (h >= 6.0 && h < 7.0) v.label = "obstructed";
      if (i == 12) v.label = "missing";  // one noisy frame at +1 h: must not raise anything
    } else {
      v.label = (h >= 1.0 && h < 3.0) || (h >= 9.0 && h < 11.0) ? "open_90" : "closed";
    }
    out.push_back(v);
  }
  return out;
}

void write_patrol_stream(const std::filesystem::path& dir, const std::vector<PatrolVisit>& visits) {
  std::filesystem::create_directories(dir);
  std::uint64_t seed = 1;
  for (std::size_t i = 0; i < visits.size(); ++i) {
    const PatrolVisit& v = visits[i];
    const std::string name = fmt::format("{}_{:.3f}", v.robot, v.stamp);
    write_pcd(dir / (name + ".pcd"), patrol_frame(v.object, v.label, seed++));
    if (i % 3 == 0)
      std::ofstream(dir / (name + ".truth.yaml"))
          << fmt::format("object: {}\nlabel: {}\nrobot: {}\nstamp: {:.3f}\n", v.object, v.label, v.robot, v.stamp);
  }
}

}  // namespace cbostm::test
