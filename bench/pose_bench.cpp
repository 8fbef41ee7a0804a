// One pose estimate of a box crop from a simulated 640x480 Astra frame (box 0.40 x 0.30 x 0.25 m at
// ~2.6 m, tilted), ours against PCL's ICP. The refinements start from the same pose, 6 deg
// and 3 cm off the truth; each run checks its own result (counters rot_err_deg, pos_err_cm).
// And a door's opening (the hall's door_101 at 30 deg, cropped by the robot's believed pose), fitted
// against the hinge alone and measured against the wall as well (counter angle_err_deg).
//
//   pose_bench --benchmark_filter=. --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/pose/pose_estimator.hpp>
#include <cbostm/synth/objects.hpp>
#include <cbostm/synth/reference_models.hpp>
#include <cbostm/synth/world.hpp>
#include <cbostm/synth/render.hpp>

#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include <cmath>
#include <map>
#include <random>
#include <tuple>

namespace {

using namespace cbostm;

struct Case {
  Eigen::Isometry3d truth = pose_from_xyz_rpy_deg({0.0, 0.0, 0.25}, {18.0, -12.0, 35.0});
  Eigen::Isometry3d start;  // perturbed truth
  Eigen::Vector3d eye{-2.4, -0.9, 1.05};
  std::vector<Eigen::Vector3f> crop;
  PoseReference model = box_reference({0.40, 0.30, 0.25});

  Case() {
    synth::Scene scene;
    synth::add_carton(scene, truth, {0.40, 0.30, 0.25});
    scene.add_box(Eigen::Vector3d(-3, -3, -0.1), Eigen::Vector3d(3, 3, 0.0), synth::materials::floor);
    Eigen::Isometry3d W_T_S = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d z = (truth.translation() - eye).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    W_T_S.linear().col(0) = x;
    W_T_S.linear().col(1) = z.cross(x);
    W_T_S.linear().col(2) = z;
    W_T_S.translation() = eye;
    std::mt19937_64 rng(7);
    const Frame f = synth::render(scene, W_T_S, synth::SensorModel{}, rng);
    AreaBox area;
    area.center = {0.0, 0.0, 0.33};
    area.size = {1.2, 1.2, 0.6};
    crop = crop_to_area(f.points, f.W_T_S, area);
    start = truth;
    start.linear() = Eigen::AngleAxisd(6.0 * EIGEN_PI / 180.0, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix() *
                     truth.linear();
    start.translation() += Eigen::Vector3d(0.02, -0.02, 0.01);
  }
  void report(benchmark::State& state, const Eigen::Isometry3d& W_T_O) const {
    const PoseError e = pose_error(W_T_O, truth, model.symmetries);
    state.counters["rot_err_deg"] = e.rotation_deg;
    state.counters["pos_err_cm"] = e.position_m * 100.0;
    state.counters["crop_points"] = static_cast<double>(crop.size());
  }
};

const Case& the_case() {
  static const Case c;
  return c;
}

void BM_Ours_FullSearch(benchmark::State& state) {
  const Case& c = the_case();
  const PoseEstimator estimator(c.model);
  PoseResult r;
  for (auto _ : state) {
    r = estimator.estimate(c.crop, c.eye);
    benchmark::DoNotOptimize(r);
  }
  if (!r.ok()) state.SkipWithError(r.reason.c_str());
  else c.report(state, r.pose->W_T_O);
}
BENCHMARK(BM_Ours_FullSearch)->Unit(benchmark::kMillisecond);

void BM_Ours_FullSearch_NoViewpoint(benchmark::State& state) {
  const Case& c = the_case();
  const PoseEstimator estimator(c.model);
  PoseResult r;
  for (auto _ : state) {
    r = estimator.estimate(c.crop);
    benchmark::DoNotOptimize(r);
  }
  if (!r.ok()) state.SkipWithError(r.reason.c_str());
  else c.report(state, r.pose->W_T_O);
}
BENCHMARK(BM_Ours_FullSearch_NoViewpoint)->Unit(benchmark::kMillisecond);

void BM_Ours_Build(benchmark::State& state) {
  const Case& c = the_case();
  for (auto _ : state) {
    PoseEstimator estimator(c.model);
    benchmark::DoNotOptimize(estimator);
  }
}
BENCHMARK(BM_Ours_Build)->Unit(benchmark::kMillisecond);

// Refinement only: our point-to-plane ICP from the perturbed start.
void BM_Ours_RefineOnly(benchmark::State& state) {
  const Case& c = the_case();
  PoseReference ref = c.model;
  ref.W_T_O = c.start;
  PoseOptions options;
  options.search = RotationSearch::nearby;
  options.keep = 1;
  options.coarse_iterations = 0;
  const PoseEstimator estimator(ref, options);
  PoseResult r;
  for (auto _ : state) {
    r = estimator.estimate(c.crop, c.eye);
    benchmark::DoNotOptimize(r);
  }
  if (!r.ok()) state.SkipWithError(r.reason.c_str());
  else c.report(state, r.pose->W_T_O);
}
BENCHMARK(BM_Ours_RefineOnly)->Unit(benchmark::kMillisecond);

// PCL on the same input: the crop thinned to 1 cm voxel means as ours does, the box model as the
// target, the same start.
pcl::PointCloud<pcl::PointXYZ>::Ptr thinned_crop(const std::vector<Eigen::Vector3f>& pts) {
  std::map<std::tuple<int, int, int>, std::pair<Eigen::Vector3d, int>> cells;
  for (const auto& p : pts) {
    if (!p.allFinite()) continue;
    auto& [sum, n] = cells[{static_cast<int>(std::floor(p.x() / 0.01)), static_cast<int>(std::floor(p.y() / 0.01)),
                            static_cast<int>(std::floor(p.z() / 0.01))}];
    sum += p.cast<double>();
    ++n;
  }
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& [key, v] : cells) {
    const Eigen::Vector3d m = v.first / v.second;
    cloud->push_back(pcl::PointXYZ(static_cast<float>(m.x()), static_cast<float>(m.y()), static_cast<float>(m.z())));
  }
  return cloud;
}

template <typename Registration>
void run_pcl(benchmark::State& state, Registration& reg) {
  const Case& c = the_case();
  auto source = thinned_crop(c.crop);
  auto target = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : c.model.points) target->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  reg.setInputSource(source);
  reg.setInputTarget(target);
  reg.setMaxCorrespondenceDistance(0.05);
  reg.setMaximumIterations(30);
  reg.setTransformationEpsilon(1e-8);
  const Eigen::Matrix4f guess = c.start.inverse().matrix().cast<float>();  // O_T_W
  pcl::PointCloud<pcl::PointXYZ> aligned;
  for (auto _ : state) {
    reg.align(aligned, guess);
    benchmark::DoNotOptimize(aligned);
  }
  Eigen::Isometry3d O_T_W(reg.getFinalTransformation().template cast<double>());
  c.report(state, O_T_W.inverse());
  state.counters["source_points"] = static_cast<double>(source->size());
}

void BM_PCL_ICP_RefineOnly(benchmark::State& state) {
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  run_pcl(state, icp);
}
BENCHMARK(BM_PCL_ICP_RefineOnly)->Unit(benchmark::kMillisecond);

struct DoorCase {
  synth::World world = synth::standard_world();
  const synth::ObjectSetup& door = world.object("door_101");
  PoseReference reference;
  Hinge hinge;
  std::vector<Eigen::Vector3f> crop;
  std::vector<Eigen::Vector3f> crop_with_wall;  // with_wall_context: what cboscan hands the estimator
  double truth_deg = 30.0;

  DoorCase() {
    const synth::ReferenceModel model = *synth::reference_model(door);
    reference.points = model.points;
    reference.normals = model.normals;
    reference.outward_normals = true;
    reference.W_T_O = model.W_T_O;
    reference.source = "door_101 leaf";
    hinge = *synth::object_hinge(door);
    synth::FrameRequest req;
    req.object = door.id;
    req.label = "open_22.5";
    req.seed = 11;
    req.robot = world.robots.front().name;
    std::mt19937_64 rng(3);
    req.state = synth::sample_state(door, "closed", synth::Split::train, rng);
    req.state->angle_deg = truth_deg;
    Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
    turn.linear() = Eigen::AngleAxisd(truth_deg * EIGEN_PI / 180.0, hinge.axis).toRotationMatrix();
    turn.translation() = hinge.point - turn.linear() * hinge.point;
    req.state->W_T_O = turn * *req.state->W_T_O;
    const synth::SynthFrame f = synth::render_object_frame(world, req);
    crop = crop_to_area(f.frame.points, f.frame.W_T_S, door.area);  // the believed sensor pose
    crop_with_wall = crop_to_area(f.frame.points, f.frame.W_T_S, with_wall_context(door.area));
  }
};

void run_door(benchmark::State& state, bool against_wall, bool wall_context = false) {
  static const DoorCase c;
  PoseOptions o;
  o.min_fitness = 0.25;
  o.hinge = HingeConstraint{c.hinge};
  o.hinge->angle_from_wall = against_wall;
  const PoseEstimator estimator(c.reference, o);
  const std::vector<Eigen::Vector3f>& points = wall_context ? c.crop_with_wall : c.crop;
  PoseResult r;
  for (auto _ : state) {
    r = estimator.estimate(points, std::nullopt, c.door.area);
    benchmark::DoNotOptimize(r);
  }
  state.counters["angle_err_deg"] = r.ok() ? std::abs(*r.pose->angle_deg - c.truth_deg) : -1.0;
  state.counters["crop_points"] = static_cast<double>(points.size());
}

void BM_Ours_DoorOpening_AgainstHinge(benchmark::State& state) { run_door(state, false); }
BENCHMARK(BM_Ours_DoorOpening_AgainstHinge)->Unit(benchmark::kMillisecond);
void BM_Ours_DoorOpening_AgainstWall(benchmark::State& state) { run_door(state, true); }
BENCHMARK(BM_Ours_DoorOpening_AgainstWall)->Unit(benchmark::kMillisecond);
// As cboscan runs it: the crop reaches 0.5 m past the area, for the wall beside the door.
void BM_Ours_DoorOpening_AgainstWallBeside(benchmark::State& state) { run_door(state, true, true); }
BENCHMARK(BM_Ours_DoorOpening_AgainstWallBeside)->Unit(benchmark::kMillisecond);

// pcl::GeneralizedIterativeClosestPoint is left out: on this input Debian's PCL 1.13 stops in an
// assertion of KdTreeFLANN::nearestKSearch ("Invalid (NaN, Inf) point coordinates"), see docs/pose.md.

}  // namespace

BENCHMARK_MAIN();
