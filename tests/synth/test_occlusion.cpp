// Data for visibility-aware classification (issue 15): tight extinguisher areas that hold the
// extinguisher, occluders anywhere on the line of sight that really hide 20-100 % of the area, and
// the seed's default output kept byte for byte.
#include <cbostm/core/error.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/synth/dataset.hpp>
#include <cbostm/synth/objects.hpp>
#include <cbostm/synth/occlusion.hpp>
#include <cbostm/synth/render.hpp>
#include <cbostm/synth/world.hpp>

#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace cbostm::synth {
namespace {

namespace fs = std::filesystem;

constexpr const char* kObject = "extinguisher_301";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}

// The number after "key: " in a truth sidecar, NaN if the key is absent.
double value_of(const std::string& yaml, const std::string& key) {
  const std::size_t at = yaml.find("\n" + key + ": ");
  if (at == std::string::npos) return std::nan("");
  return std::stod(yaml.substr(at + key.size() + 3));
}

World tight_world() { return standard_world({"extinguisher"}, 3, 1, {}, {.areas = AreaStyle::tight}); }

// The area's point p_W in its own frame A, and whether it lies inside, `margin` in from each face.
bool inside(const AreaBox& area, const Eigen::Vector3d& p_W, double margin) {
  const Eigen::Vector3d p_A = area.W_T_A().inverse() * p_W;
  return (p_A.cwiseAbs().array() <= (area.size / 2.0 - Eigen::Vector3d::Constant(margin)).array()).all();
}

// The world point of pixel (u, v) at optical depth z.
Eigen::Vector3d seen_point(const SensorModel& s, const Eigen::Isometry3d& W_T_S, int u, int v, float z) {
  return W_T_S * Eigen::Vector3d((u - s.cx()) / s.fx() * z, (v - s.cy()) / s.fy() * z, z);
}

TEST(SynthTightArea, HoldsTheExtinguisherWithTheWallFaceMidCell) {
  const World world = tight_world();
  const ObjectSetup& o = world.object(kObject);
  EXPECT_NEAR(o.area.size.x(), 0.45, 1e-12);
  EXPECT_NEAR(o.area.size.y(), 0.35, 1e-12);
  EXPECT_EQ(o.grid, (GridShape{7, 5, 12}));
  // Along y of F the cells start at the area's front face; the wall face (y = 0) is half a cell in.
  const Eigen::Vector3d c_F = o.W_T_F.inverse() * o.area.center;
  const double cell = o.area.size.y() / o.grid.ny;
  const double from_front = 0.0 - (c_F.y() - o.area.size.y() / 2.0);
  EXPECT_NEAR(std::fmod(from_front, cell), cell / 2.0, 1e-9);

  // All of the extinguisher's solids, with 4 cm to spare on every side but the wall's (the bracket
  // is on the wall face, half a cell in from the back).
  Scene extinguisher;
  add_extinguisher(extinguisher, o.W_T_F, true);
  const Eigen::Matrix3d R_WA = o.area.W_T_A().linear();
  for (int i = 0; i < 3; ++i) {
    for (const double sign : {1.0, -1.0}) {
      const Eigen::Vector3d n = sign * R_WA.col(i);
      const double margin = i == 1 && sign > 0.0 ? cell / 2.0 - 1e-9 : 0.04;
      EXPECT_LE(support(extinguisher, n) - n.dot(o.area.center), o.area.size[i] / 2.0 - margin) << "axis " << i;
    }
  }
  // And every point of it the sensor sees from the stop lies in the area.
  SensorModel sensor = SensorModel::ideal();
  sensor.width = 320;
  sensor.height = 240;
  const Eigen::Isometry3d W_T_S = o.stop * world.robots.front().R_T_S_true;
  const std::vector<float> depth = render_exact_depth(extinguisher, W_T_S, sensor);
  int seen = 0;
  for (int v = 0; v < sensor.height; ++v) {
    for (int u = 0; u < sensor.width; ++u) {
      const float z = depth[static_cast<std::size_t>(v) * sensor.width + u];
      if (std::isnan(z)) continue;
      EXPECT_TRUE(inside(o.area, seen_point(sensor, W_T_S, u, v, z), 0.0)) << u << "," << v;
      ++seen;
    }
  }
  EXPECT_GT(seen, 500);
}

TEST(SynthTightArea, SiteFileCarriesIt) {
  const test::TempDir dir;
  const Site site = load_site(dir.write("site.yaml", site_yaml(tight_world())));
  const ObjectSpec& o = site.object(kObject);
  EXPECT_NEAR(o.area.size.y(), 0.35, 1e-9);
  EXPECT_NEAR(o.area.size.z(), 0.8, 1e-9);
  EXPECT_EQ(o.grid, (GridShape{7, 5, 12}));
  // Doors and windows keep theirs.
  const World both = standard_world({"door", "window"}, 1, 1, {}, {.areas = AreaStyle::tight});
  const World standard = standard_world({"door", "window"}, 1, 1);
  EXPECT_EQ(site_yaml(both), site_yaml(standard));
}

// Two full ray casts of the scene, without and with the occluder: of the pixels whose first hit lies
// in the area without it, the share whose hit comes nearer with it.
double hidden_share_by_two_casts(const Scene& without, const Scene& occluder, const AreaBox& area,
                                 const Eigen::Isometry3d& W_T_S, const SensorModel& sensor) {
  Scene with = without;
  with.append(occluder);
  const std::vector<float> before = render_exact_depth(without, W_T_S, sensor);
  const std::vector<float> after = render_exact_depth(with, W_T_S, sensor);
  int in_area = 0;
  int hidden = 0;
  for (int v = 0; v < sensor.height; ++v) {
    for (int u = 0; u < sensor.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * sensor.width + u;
      const float z = before[i];
      if (std::isnan(z)) continue;
      if (!inside(area, seen_point(sensor, W_T_S, u, v, z), 0.0)) continue;
      ++in_area;
      // NaN after: the occluder came within the sensor's minimum range, hiding it all the same.
      hidden += std::isnan(after[i]) || after[i] < z - 1e-4f;
    }
  }
  return static_cast<double>(hidden) / in_area;
}

TEST(SynthLineOfSight, HiddenShareIsWhatTwoRayCastsSee) {
  const World world = tight_world();
  const ObjectSetup& o = world.object(kObject);
  Scene scene = world.building;
  add_extinguisher(scene, o.W_T_F, true);
  SensorModel sensor;
  sensor.width = 320;
  sensor.height = 240;
  const Eigen::Isometry3d W_T_S = o.stop * world.robots.front().R_T_S_true;
  OccluderOptions options;
  options.placement = OccluderPlacement::line_of_sight;
  options.max_distance = 1.2;
  std::mt19937_64 rng(3);
  for (const char* kind : {"box", "bin", "chair", "person"}) {
    const Scene shape = occluder_shape(kind, rng);
    const PlacedOccluder p = place_on_line_of_sight(scene, world.building, shape, o.W_T_F, o.area, W_T_S, sensor,
                                                    options, rng);
    EXPECT_GE(p.hidden_share, 0.2) << kind;
    EXPECT_NEAR(p.hidden_share, hidden_share_by_two_casts(scene, p.scene, o.area, W_T_S, sensor), 1e-3) << kind;
    // The occluder's side nearest the wall is `distance` out from the wall face.
    EXPECT_NEAR(support(p.scene, o.W_T_F.linear().col(1)) - o.W_T_F.linear().col(1).dot(o.W_T_F.translation()),
                -p.distance, 1e-9)
        << kind;
    EXPECT_GE(p.distance, 0.2);
    EXPECT_LE(p.distance, 1.2);
  }
}

DatasetOptions line_of_sight_dataset(const fs::path& out) {
  DatasetOptions d;
  d.out = out;
  d.seed = 11;
  d.train = 0;
  d.test = 8;
  d.scenes = {"extinguisher"};
  d.sensor.width = 160;
  d.sensor.height = 120;
  d.areas = AreaStyle::tight;
  d.occluders.placement = OccluderPlacement::line_of_sight;
  return d;
}

TEST(SynthLineOfSight, EveryObstructedFrameIsObstructed) {
  const test::TempDir tmp;
  const DatasetOptions d = line_of_sight_dataset(tmp / "los");
  write_dataset(d);
  int frames = 0;
  for (const auto& e : fs::directory_iterator(d.out / "test" / kObject / "obstructed")) {
    const std::string name = e.path().filename().string();
    if (name.find(".truth.yaml") == std::string::npos) continue;
    const std::string t = slurp(e.path());
    EXPECT_NE(t.find("\noccluder: "), std::string::npos) << name;
    const double share = value_of(t, "hidden_share");
    const double distance = value_of(t, "occluder_distance");
    EXPECT_GE(share, 0.2) << name;
    EXPECT_LE(share, 1.0) << name;
    EXPECT_GE(distance, 0.2) << name;
    EXPECT_LE(distance, 0.6) << name;
    ++frames;
  }
  EXPECT_EQ(frames, 8);
  // Nothing hides a present or missing extinguisher.
  for (const char* label : {"present", "missing"}) {
    for (const auto& e : fs::directory_iterator(d.out / "test" / kObject / label)) {
      if (e.path().extension() == ".yaml") {
        EXPECT_EQ(slurp(e.path()).find("hidden_share"), std::string::npos);
      }
    }
  }
  const std::string info = slurp(d.out / "synth.yaml");
  EXPECT_NE(info.find("areas: tight\n"), std::string::npos) << info;
  EXPECT_NE(info.find("occluders: line-of-sight\n"), std::string::npos) << info;
  EXPECT_NE(info.find("occluder_distance: [0.2, 0.6]"), std::string::npos) << info;
  EXPECT_NE(slurp(d.out / "site.yaml").find("size: [0.45, 0.35, 0.8]"), std::string::npos);
}

TEST(SynthLineOfSight, FarOccludersKeepToTheirRange) {
  const World world = tight_world();
  FrameRequest req;
  req.object = kObject;
  req.label = "obstructed";
  req.sensor.width = 160;
  req.sensor.height = 120;
  req.occluders.placement = OccluderPlacement::line_of_sight;
  req.occluders.min_distance = 0.8;
  req.occluders.max_distance = 1.5;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    req.seed = seed;
    const SynthFrame f = render_object_frame(world, req);
    EXPECT_GE(f.truth.state.occluder_distance, 0.8);
    EXPECT_LE(f.truth.state.occluder_distance, 1.5);
    EXPECT_GE(f.truth.state.hidden_share, 0.2) << f.truth.state.occluder;
    EXPECT_LE(f.truth.state.hidden_share, 1.0);
  }
  req.occluders.max_distance = 2.0;  // the occluder would stand at the robot
  EXPECT_THROW((void)render_object_frame(world, req), Error);
}

// The default (standard areas, in-area occluders) writes what the seed's code wrote: these are the
// bytes of `cboscan synth --seed 4 --train 0 --test 1 --scenes extinguisher --robots 2 --width 160
// --height 120` built from main before the line-of-sight options (1f68542). A compiler or libm that
// rounds differently could move the PCD's hash too; check with `diff -r` against that build before
// pinning a new one.
TEST(SynthLineOfSight, DefaultOutputIsTheSeeds) {
  const test::TempDir tmp;
  DatasetOptions d;
  d.out = tmp / "default";
  d.seed = 4;
  d.train = 0;
  d.test = 1;
  d.scenes = {"extinguisher"};
  d.robots = 2;
  d.sensor.width = 160;
  d.sensor.height = 120;
  write_dataset(d);
  const fs::path dir = d.out / "test" / kObject / "obstructed";
  EXPECT_EQ(slurp(dir / "r1_000002.truth.yaml"),
            "object: extinguisher_301\nmodel: extinguisher\nlabel: obstructed\nrobot: r1\nstamp: 1765540804.000\n"
            "base_pose: { xyz: [11.0145, 1.5673, 0], rpy: [0, 0, 91.825] }\n"
            "sensor_pose: { xyz: [11.0058, 1.7065, 1.0424], rpy: [-89.914, 1.446, -0.542] }\n"
            "occluder: box\n");
  EXPECT_EQ(fnv1a(slurp(dir / "r1_000002.pcd")), 0x73a853f8d5466d81ULL);
  EXPECT_EQ(fnv1a(slurp(d.out / "test" / kObject / "present" / "r1_000000.pcd")), 0x3b085973a4337a52ULL);
  EXPECT_EQ(slurp(d.out / "synth.yaml").find("occluders:"), std::string::npos);
}

}  // namespace
}  // namespace cbostm::synth
