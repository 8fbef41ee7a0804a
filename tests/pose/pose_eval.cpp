// The pose figures of docs/pose.md on simulated frames: box at random orientations, chair at random
// yaw (upright, leaning, lying), doors at random angles 0-90 deg, default Astra sensor model.
//
//   pose_eval [--frames N] [--seed S] [--localisation sensor|believed] [--door hinge|free] [--chair yaw|full]
//             [--only box|chair|door] [--no-viewpoint] [--drop-floor] [--rest] [--verbose]
//
// --no-viewpoint: the box too without the back-face test (chair and door never use it).
// `sensor` crops with the true sensor pose, so the errors are the estimator's own; `believed` uses the
// pose the robot believes (default localisation noise of the simulator), as cboscan classify would.
#include "scene_sampling.hpp"

#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/pose/pose_estimator.hpp>
#include <cbostm/synth/world.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace cbostm;

struct Stats {
  std::vector<double> position, rotation, angle, ms;
  std::vector<double> position_in_sensor, rotation_in_sensor;  // of S_T_O: blind to the localisation error
  std::size_t frames = 0, no_pose = 0;
  std::map<std::string, int> reasons;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

void print_row(const char* what, const std::vector<double>& v, double scale, const char* unit) {
  if (v.empty()) return;
  std::printf("    %-10s median %7.2f  p95 %7.2f  max %7.2f %s\n", what, scale * percentile(v, 50), scale * percentile(v, 95),
              scale * percentile(v, 100), unit);
}

void print(const std::string& name, const Stats& s) {
  std::printf("%s: %zu frames, %zu without a pose", name.c_str(), s.frames, s.no_pose);
  for (const auto& [reason, n] : s.reasons) std::printf(" [%d: %s]", n, reason.c_str());
  std::printf("\n");
  print_row("position", s.position, 100.0, "cm");
  print_row("rotation", s.rotation, 1.0, "deg");
  print_row("angle", s.angle, 1.0, "deg");
  bool differs = false;  // with the true sensor pose the two frames give the same errors
  for (std::size_t i = 0; i < s.position.size() && i < s.position_in_sensor.size(); ++i)
    differs = differs || std::abs(s.position[i] - s.position_in_sensor[i]) > 1e-6;
  if (differs) {
    print_row("S position", s.position_in_sensor, 100.0, "cm");
    print_row("S rotation", s.rotation_in_sensor, 1.0, "deg");
  }
  print_row("time", s.ms, 1.0, "ms");
}

std::string reason_kind(const std::string& r) { return r.substr(0, r.find(':')); }

}  // namespace

int main(int argc, char** argv) {
  int frames = 60;
  std::uint64_t seed = 1;
  bool believed = false;
  bool door_free = false;
  std::string only;
  bool verbose = false;
  bool chair_full = false;
  bool use_viewpoint = true;
  bool drop_floor = false;
  bool rests = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--frames" && has_value) frames = std::stoi(argv[++i]);
    else if (a == "--seed" && has_value) seed = std::stoull(argv[++i]);
    else if (a == "--localisation" && has_value) believed = std::strcmp(argv[++i], "believed") == 0;
    else if (a == "--door" && has_value) door_free = std::strcmp(argv[++i], "free") == 0;
    else if (a == "--only" && has_value) only = argv[++i];
    else if (a == "--verbose") verbose = true;
    else if (a == "--no-viewpoint") use_viewpoint = false;
    else if (a == "--drop-floor") drop_floor = true;
    else if (a == "--rest") rests = true;
    else if (a == "--chair" && has_value) chair_full = std::strcmp(argv[++i], "full") == 0;
    else {
      std::fprintf(stderr, "usage: pose_eval [--frames N] [--seed S] [--localisation sensor|believed] "
                           "[--door hinge|free] [--chair yaw|full] [--only box|chair|door] [--no-viewpoint] [--drop-floor] [--rest] [--verbose]\n");
      return 2;
    }
  }
  const synth::World world = synth::standard_world();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::map<std::string, Stats> stats;

  // The back-face test suits solid objects (the box); the chair's legs and 2.5 cm backrest are thinner
  // than the depth noise puts points behind their front faces, so the chair and door go without it.
  auto run = [&](const synth::ObjectSetup& object, const PoseEstimator& estimator, const std::string& key,
                 const synth::ObjectState& state, std::uint64_t frame_seed, const std::vector<Eigen::Isometry3d>& sym,
                 const std::optional<Hinge>& hinge, const Eigen::Isometry3d& W_T_O_closed) {
    const synth::SynthFrame f = test::render_state(world, object, state, frame_seed);
    const Eigen::Isometry3d W_T_S = believed ? f.frame.W_T_S : f.truth.sensor_pose;
    const std::vector<Eigen::Vector3f> crop =
        crop_to_area(f.frame.points, W_T_S, hinge ? with_wall_context(object.area) : object.area);
    const auto t0 = std::chrono::steady_clock::now();
    const PoseResult r =
        estimator.estimate(crop, use_viewpoint && object.model == synth::Model::box
                                     ? std::optional<Eigen::Vector3d>(W_T_S.translation())
                                     : std::nullopt,
                         object.area);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    Stats& s = stats[key];
    ++s.frames;
    s.ms.push_back(ms);
    if (!r.ok()) {
      ++s.no_pose;
      ++s.reasons[reason_kind(r.reason)];
      if (verbose) std::printf("  %s seed %llu: %s\n", key.c_str(), static_cast<unsigned long long>(frame_seed), r.reason.c_str());
      return;
    }
    const PoseError e = pose_error(r.pose->W_T_O, *f.truth.state.W_T_O, sym);
    if (verbose) {
      Eigen::AlignedBox3d ext;
      for (const auto& p : crop) ext.extend(f.truth.state.W_T_O->inverse() * p.cast<double>());
      const Eigen::Vector3d d = f.truth.state.W_T_O->inverse() * r.pose->W_T_O.translation();
      std::printf("  estimate origin in true O: %.3f %.3f %.3f\n", d.x(), d.y(), d.z());
      std::printf("  crop %zu points, in true O: min %.2f %.2f %.2f max %.2f %.2f %.2f\n", crop.size(), ext.min().x(),
                  ext.min().y(), ext.min().z(), ext.max().x(), ext.max().y(), ext.max().z());
      const Eigen::Vector3d rt = rpy_deg_from_rotation(f.truth.state.W_T_O->linear());
      const Eigen::Vector3d re = rpy_deg_from_rotation(r.pose->W_T_O.linear());
      std::printf("  %s seed %llu: %zu points, fitness %.2f rmse %.1f mm, error %.1f cm %.1f deg; truth rpy %.0f %.0f %.0f, "
                  "estimate %.0f %.0f %.0f\n",
                  key.c_str(), static_cast<unsigned long long>(frame_seed), r.points, r.pose->fitness,
                  r.pose->rmse * 1e3, e.position_m * 100, e.rotation_deg, rt.x(), rt.y(), rt.z(), re.x(), re.y(), re.z());
    }
    s.position.push_back(e.position_m);
    s.rotation.push_back(e.rotation_deg);
    // The same in the sensor frame: the estimate through the pose the crop used, the truth through the true one.
    const PoseError es = pose_error(W_T_S.inverse() * r.pose->W_T_O, f.truth.sensor_pose.inverse() * *f.truth.state.W_T_O, sym);
    s.position_in_sensor.push_back(es.position_m);
    s.rotation_in_sensor.push_back(es.rotation_deg);
    if (hinge) {
      const double a = r.pose->angle_deg ? *r.pose->angle_deg : hinge_angle_deg(r.pose->W_T_O, W_T_O_closed, *hinge);
      s.angle.push_back(std::abs(a - f.truth.state.angle_deg));
    }
  };

  std::uint64_t frame_seed = seed * 100000;
  if (only.empty() || only == "box") {
    const synth::ObjectSetup& box = world.object("box_401");
    PoseOptions options;
    options.drop_support_plane = drop_floor;
    options.rests_on_support = rests;
    const PoseEstimator estimator(box_reference({0.40, 0.30, 0.25}, 0.005, box.W_T_F), options);
    for (int i = 0; i < frames; ++i) {
      const synth::ObjectState st = synth::sample_state(box, "present", synth::Split::test, rng);
      run(box, estimator, "box", st, ++frame_seed, estimator.reference().symmetries, std::nullopt, {});
    }
  }
  if (only.empty() || only == "chair") {
    const synth::ObjectSetup& chair = world.object("chair_501");
    PoseReference ref = test::chair_reference();
    ref.W_T_O = chair.W_T_F;
    PoseOptions options;
    options.drop_support_plane = drop_floor;
    options.rests_on_support = rests;
    // Upright chairs: a yaw search about the world z axis (ICP still finds a lean); `full` for any pose.
    options.search = chair_full ? RotationSearch::full : RotationSearch::yaw;
    const PoseEstimator estimator(ref, options);
    for (int i = 0; i < frames; ++i) {
      const synth::ObjectState st = synth::sample_state(chair, "present", synth::Split::test, rng);
      const double tilt = std::acos(std::clamp(st.W_T_O->linear()(2, 2), -1.0, 1.0)) * 180.0 / std::numbers::pi;
      const std::string key = tilt < 1.0 ? "chair upright" : (tilt < 45.0 ? "chair leaning" : "chair lying");
      run(chair, estimator, key, st, ++frame_seed, {}, std::nullopt, {});
    }
  }
  if (only.empty() || only == "door") {
    for (const char* id : {"door_101", "door_102"}) {
      const synth::ObjectSetup& door = world.object(id);
      const test::HingedDoor hinged = test::hinged_door(door);
      const PoseReference& ref = hinged.reference;
      const Hinge& hinge = hinged.hinge;
      PoseOptions options;
      options.drop_support_plane = drop_floor;
    options.rests_on_support = rests;
      options.min_fitness = 0.25;  // the crop holds the door frame and architrave too, which the leaf does not explain
      if (door_free) options.search = RotationSearch::yaw;
      else options.hinge = HingeConstraint{hinge};
      const PoseEstimator estimator(ref, options);
      for (int i = 0; i < frames / 2; ++i) {
        const synth::ObjectState st = hinged.opened(door, 90.0 * uniform(rng));
        run(door, estimator, "door", st, ++frame_seed, {}, hinge, ref.W_T_O);
      }
    }
  }
  std::printf("pose_eval: %d frames per model, seed %llu, localisation %s, door %s, chair %s search\n", frames,
              static_cast<unsigned long long>(seed), believed ? "believed" : "sensor (exact)",
              door_free ? "free 6-DoF + hinge_angle_deg" : "hinge-constrained", chair_full ? "full" : "yaw");
  for (const auto& [name, s] : stats) print(name, s);
  return 0;
}
