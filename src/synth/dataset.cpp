#include <cbostm/synth/dataset.hpp>

#include "util/atomic_file.hpp"
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/viz/depth_picture.hpp>
#include <cbostm/synth/reference_models.hpp>

#include "dataset_io.hpp"
#include "seed.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace cbostm::synth {
namespace detail {

void prepare_output(const std::filesystem::path& out, bool force) {
  namespace fs = std::filesystem;
  if (out.empty()) throw Error("synth: no output directory given");
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec)) throw Error(fmt::format("{}: exists and is not a directory", out.string()));
    if (!fs::is_empty(out, ec) && !force)
      throw Error(fmt::format("{}: directory is not empty, and writing into it was not asked for (force)", out.string()));
  }
  fs::create_directories(out, ec);
  if (ec) throw Error(fmt::format("{}: cannot create directory: {}", out.string(), ec.message()));
}

void write_frame(const std::filesystem::path& dir, const std::string& name, const SynthFrame& frame) {
  write_pcd(dir / (name + ".pcd"), frame.frame, PcdEncoding::binary_compressed);
  write_file_atomically(dir / (name + ".truth.yaml"), truth_yaml(frame.truth));
}

std::uint64_t text_hash(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}

std::string describe(const SensorModel& s, const World& world) {
  std::string y = "sensor:\n";
  y += fmt::format("  width: {}\n  height: {}\n  fov_h_deg: {}\n  fov_v_deg: {}\n", s.width, s.height, s.fov_h_deg,
                   s.fov_v_deg);
  y += fmt::format("  min_range: {}\n  max_range: {}\n  baseline: {}\n  projector_offset: {}\n  subpixel: {}\n",
                   s.min_range, s.max_range, s.baseline, s.projector_offset, s.subpixel);
  y += fmt::format("  noise_k: {}\n  noise_scale: {}\n  depth_unit: {}\n", s.noise_k, s.noise_scale, s.depth_unit);
  y += fmt::format("  signal_lo: {}\n  signal_hi: {}\n  max_incidence_deg: {}\n", s.signal_lo, s.signal_hi,
                   s.max_incidence_deg);
  y += fmt::format("  edge_jump: {}\n  edge_dropout: {}\n  edge_flying: {}\n  thin_px: {}\n  missing: {}\n", s.edge_jump,
                   s.edge_dropout, s.edge_flying, s.thin_px, s.missing);
  const PoseNoise& n = world.noise;
  y += fmt::format(
      "pose_noise: {{ stop_xy: {}, stop_yaw_deg: {}, localisation_xy: {}, localisation_yaw_deg: {}, "
      "extrinsic_xyz: {}, extrinsic_rpy_deg: {} }}\n",
      n.stop_xy, n.stop_yaw_deg, n.localisation_xy, n.localisation_yaw_deg, n.extrinsic_xyz, n.extrinsic_rpy_deg);
  y += "true_sensor_mounts:  # R_T_S the frames were rendered with; site.yaml holds the nominal one\n";
  for (const auto& r : world.robots) {
    const Eigen::Vector3d t = r.R_T_S_true.translation();
    const Eigen::Vector3d rpy = rpy_deg_from_rotation(r.R_T_S_true.linear());
    y += fmt::format("  {}: {{ xyz: [{:.4f}, {:.4f}, {:.4f}], rpy: [{:.3f}, {:.3f}, {:.3f}] }}\n", r.name, t.x(), t.y(),
                     t.z(), rpy.x(), rpy.y(), rpy.z());
  }
  return y;
}

std::string describe_options(AreaStyle areas, const OccluderOptions& occluders) {
  if (areas == AreaStyle::standard && occluders.placement == OccluderPlacement::in_area) return "";
  std::string y = fmt::format("areas: {}\noccluders: {}\n", to_string(areas), to_string(occluders.placement));
  if (occluders.placement == OccluderPlacement::line_of_sight)
    y += fmt::format("occluder_distance: [{}, {}]  # m from the wall face; hidden share at least {}\n",
                     occluders.min_distance, occluders.max_distance, occluders.min_hidden_share);
  return y;
}

void write_references(const std::filesystem::path& out, const World& world) {
  for (const ObjectSetup& object : world.objects) {
    const std::optional<ReferenceModel> model = reference_model(object);
    if (!model) continue;
    Frame cloud;  // points and outward normals in O; VIEWPOINT = W_T_O of the reference
    cloud.points = model->points;
    cloud.normals = model->normals;
    cloud.width = static_cast<std::uint32_t>(cloud.points.size());
    cloud.height = 1;
    cloud.W_T_S = model->W_T_O;
    cloud.source = object.id;
    std::error_code ec;
    std::filesystem::create_directories(out / "references", ec);
    if (ec) throw Error(fmt::format("{}: cannot create directory: {}", (out / "references").string(), ec.message()));
    write_pcd(out / "references" / (object.id + ".pcd"), cloud, PcdEncoding::binary);
  }
}

std::vector<const RobotSetup*> robots_of(const World& world, const std::vector<std::string>& names, const char* what) {
  std::vector<const RobotSetup*> out;
  if (names.empty()) {
    for (const RobotSetup& r : world.robots) out.push_back(&r);
    return out;
  }
  for (const std::string& name : names) {
    const auto it = std::find_if(world.robots.begin(), world.robots.end(), [&](const RobotSetup& r) { return r.name == name; });
    if (it == world.robots.end())
      throw Error(fmt::format("synth: --{}: no robot '{}' (robots r1..r{})", what, name, world.robots.size()));
    if (std::find(out.begin(), out.end(), &*it) != out.end())
      throw Error(fmt::format("synth: --{}: robot '{}' listed twice", what, name));
    out.push_back(&*it);
  }
  return out;
}

std::string describe_robots(const DatasetOptions& o, const World& world) {
  std::string y;
  if (!o.train_robots.empty()) y += fmt::format("train_robots: [{}]\n", fmt::join(o.train_robots, ", "));
  if (!o.test_robots.empty()) y += fmt::format("test_robots: [{}]\n", fmt::join(o.test_robots, ", "));
  if (o.mount_drift.any()) {
    y += fmt::format("mount_drift: {{ xyz: {}, rpy_deg: {} }}  # first frame to last, linear in generation order\n",
                     o.mount_drift.xyz, o.mount_drift.rpy_deg);
    y += "final_sensor_mounts:  # R_T_S of the last frame; each frame's own is in its truth (sensor_pose)\n";
    for (const RobotSetup& r : world.robots) {
      const Eigen::Isometry3d m = drifted_mount(r, o.seed, o.mount_drift, 1.0);
      const Eigen::Vector3d t = m.translation();
      const Eigen::Vector3d rpy = rpy_deg_from_rotation(m.linear());
      y += fmt::format("  {}: {{ xyz: [{:.4f}, {:.4f}, {:.4f}], rpy: [{:.3f}, {:.3f}, {:.3f}] }}\n", r.name, t.x(), t.y(),
                       t.z(), rpy.x(), rpy.y(), rpy.z());
    }
  }
  return y;
}

}  // namespace detail

DatasetSummary write_dataset(const DatasetOptions& o) {
  if (o.train < 0 || o.train > 100000) throw Error(fmt::format("synth: train: {} frames per label is not in 0..100000", o.train));
  if (o.test < 0 || o.test > 100000) throw Error(fmt::format("synth: test: {} frames per label is not in 0..100000", o.test));
  o.sensor.validate();
  o.occluders.validate();
  const World world = standard_world(o.scenes, o.robots, o.seed, o.noise, {.areas = o.areas});
  // Checked before anything is written, so that a bad option leaves no half dataset behind.
  const std::vector<const RobotSetup*> train_robots = detail::robots_of(world, o.train_robots, "train-robots");
  const std::vector<const RobotSetup*> test_robots = detail::robots_of(world, o.test_robots, "test-robots");
  if (o.mount_drift.xyz < 0.0 || o.mount_drift.xyz > 0.5 || o.mount_drift.rpy_deg < 0.0 || o.mount_drift.rpy_deg > 30.0)
    throw Error(fmt::format("synth: mount drift {} m, {} deg: expected 0..0.5 m and 0..30 deg", o.mount_drift.xyz,
                            o.mount_drift.rpy_deg));
  detail::prepare_output(o.out, o.force);
  write_file_atomically(o.out / "site.yaml", site_yaml(world));
  detail::write_references(o.out, world);


  DatasetSummary summary;
  summary.objects = world.objects.size();
  summary.robots = o.robots;
  std::array<std::size_t, 2> split_frames{};
  for (const Split split : {Split::train, Split::test}) {
    const int count = split == Split::train ? o.train : o.test;
    for (const ObjectSetup& object : world.objects)
      for (const std::string& label : object.labels)
        if (split != Split::train || label != "obstructed")
          split_frames[split == Split::train ? 0 : 1] += static_cast<std::size_t>(count);
  }
  const std::size_t total_frames = split_frames[0] + split_frames[1];
  std::size_t counter = 0;  // generation order, in every frame name
  for (const Split split : {Split::train, Split::test}) {
    const char* split_name = split == Split::train ? "train" : "test";
    const int count = split == Split::train ? o.train : o.test;
    const std::vector<const RobotSetup*>& robots = split == Split::train ? train_robots : test_robots;
    const std::size_t frames = split_frames[split == Split::train ? 0 : 1];
    o.progress.begin_phase(split_name, frames);
    for (const ObjectSetup& object : world.objects) {
      for (const std::string& label : object.labels) {
        if (split == Split::train && label == "obstructed") continue;  // inferred by elimination
        const std::filesystem::path dir = o.out / split_name / object.id / label;
        const std::uint64_t stream = mix_seed(o.seed, detail::text_hash(fmt::format("{}/{}/{}", split_name, object.id, label)));
        for (int i = 0; i < count; ++i, ++counter) {
          FrameRequest req;
          req.object = object.id;
          req.label = label;
          const RobotSetup& robot = *robots[static_cast<std::size_t>(i) % robots.size()];
          req.robot = robot.name;
          req.seed = mix_seed(stream, static_cast<std::uint64_t>(i));
          req.split = split;
          // Train frames take the label's set-ups in turn, each robot seeing every one.
          if (split == Split::train) req.variant = i / static_cast<int>(robots.size());
          if (o.mount_drift.any())
            req.R_T_S_true = drifted_mount(robot, o.seed, o.mount_drift,
                                                   total_frames > 1 ? static_cast<double>(counter) /
                                                                          static_cast<double>(total_frames - 1)
                                                                    : 0.0);
          req.stamp = o.start_stamp + 2.0 * static_cast<double>(counter);
          req.sensor = o.sensor;
          req.person_probability = o.person_probability;
          req.clutter_probability = o.clutter_probability;
          req.occluders = o.occluders;
          const std::string name = fmt::format("{}_{:06d}", req.robot, counter);
          detail::write_frame(dir, name, render_object_frame(world, req));
          ++(split == Split::train ? summary.train_frames : summary.test_frames);
          o.progress.done(fmt::format("{}/{}/{}/{}.pcd", split_name, object.id, label, name));
        }
      }
    }
    o.progress.end_phase();
  }

  if (o.preview) {
    // One clean view per state (and per occluder), from r1 at the planned stop.
    std::size_t pictures = 0;
    for (const ObjectSetup& object : world.objects)
      for (const std::string& label : object.labels) pictures += label == "obstructed" ? 4 : 1;
    o.progress.begin_phase("preview", pictures);
    for (const ObjectSetup& object : world.objects) {
      for (const std::string& label : object.labels) {
        const bool obstructed = label == "obstructed";
        for (const char* occluder : {"box", "bin", "chair", "person"}) {
          FrameRequest req;
          req.object = object.id;
          req.label = label;
          req.robot = world.robots.front().name;
          req.seed = mix_seed(o.seed, detail::text_hash(fmt::format("preview/{}/{}/{}", object.id, label, occluder)));
          req.sensor = o.sensor;
          req.person_probability = 0.0;
          req.clutter_probability = 0.0;
          req.occluders = o.occluders;
          std::string name = fmt::format("{}_{}", object.id, label);
          if (obstructed) {
            std::mt19937_64 rng(req.seed);
            ObjectState state = sample_state(object, label, Split::test, rng);
            state.occluder = occluder;
            req.state = state;
            name += std::string("_") + occluder;
          } else if (object.model == Model::door) {  // exactly at the label's angle
            std::mt19937_64 rng(req.seed);
            ObjectState state = sample_state(object, label, Split::train, rng);
            state.angle_deg = label == "closed" ? 0.0 : std::stod(label.substr(5));
            state.W_T_O = door_leaf_pose(object.W_T_F, state.angle_deg, DoorGeometry{.hinge_left = object.hinge_left});
            req.state = state;
          }
          viz::write_depth_picture(o.out / "preview" / (name + ".png"), render_object_frame(world, req).frame,
                              {.scale = o.preview_scale, .caption = name});
          ++summary.previews;
          o.progress.done(fmt::format("preview/{}.png", name));
          if (!obstructed) break;
        }
      }
    }
    o.progress.end_phase();
  }

  std::string info = fmt::format(
      "# How this dataset was made (cboscan synth). Frames: <robot>_<n>.pcd, n in generation order.\n"
      "seed: {}\ntrain_per_label: {}\ntest_per_label: {}\nscenes: [{}]\nrobots: {}\n"
      "person_probability: {}\nclutter_probability: {}\n",
      o.seed, o.train, o.test, fmt::join(o.scenes, ", "), o.robots, o.person_probability, o.clutter_probability);
  info += detail::describe_robots(o, world);
  write_file_atomically(o.out / "synth.yaml",
                        info + detail::describe_options(o.areas, o.occluders) + detail::describe(o.sensor, world));
  return summary;
}

}  // namespace cbostm::synth
