// The simulator's geometry against what it was told to build: distances, glass, door angles,
// truth poses, and the nominal sensor mount.
#include <cbostm/core/rotation.hpp>
#include <cbostm/synth/render.hpp>
#include <cbostm/synth/world.hpp>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace cbostm::synth {
namespace {

// The nominal mount: a camera at the world origin looking along +x, level, 1.05 m up.
Eigen::Isometry3d level_camera() { return pose_from_xyz_rpy_deg({0.0, 0.0, 1.05}, {-90.0, 0.0, -90.0}); }

std::vector<Eigen::Vector3d> world_points(const Frame& f, const Eigen::Isometry3d& W_T_S) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : f.points)
    if (std::isfinite(p.z())) out.push_back(W_T_S * p.cast<double>());
  return out;
}

TEST(SynthGeometry, NominalMountLooksForwardWithXRightAndYDown) {
  const Eigen::Matrix3d R = rotation_from_rpy_deg({-90.0, 0.0, -90.0});
  EXPECT_TRUE((R * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));   // optical z = forward
  EXPECT_TRUE((R * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));  // optical x = right
  EXPECT_TRUE((R * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));  // optical y = down
}

TEST(SynthGeometry, WallComesBackAtItsDistanceWithinSigma) {
  const SensorModel sensor;  // the Astra defaults, all effects on
  for (const double D : {1.5, 3.0, 5.0}) {
    Scene scene;
    scene.add_box(Eigen::Vector3d(D, -20.0, -20.0), Eigen::Vector3d(D + 0.2, 20.0, 20.0), materials::wall);
    std::mt19937_64 rng(42);
    const Frame f = render(scene, level_camera(), sensor, rng);
    ASSERT_EQ(f.width, 640u);
    ASSERT_EQ(f.height, 480u);
    // The centre 200 x 200 pixels: the wall is square to the optical axis, so z = D everywhere.
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int v = 140; v < 340; ++v)
      for (int u = 220; u < 420; ++u) {
        const float z = f.points[static_cast<std::size_t>(v) * 640 + u].z();
        if (!std::isfinite(z)) continue;
        sum += z;
        sum2 += z * z;
        ++n;
      }
    ASSERT_GT(n, 0.95 * 200 * 200) << "D = " << D;
    const double mean = sum / n;
    const double sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
    const double sigma = sensor.sigma(D);
    EXPECT_NEAR(mean, D, sigma) << "D = " << D;
    EXPECT_GT(sd, 0.6 * sigma) << "D = " << D;
    EXPECT_LT(sd, 1.6 * sigma) << "D = " << D;
  }
}

TEST(SynthGeometry, ExactDepthOfAWallIsItsDistance) {
  Scene scene;
  scene.add_box(Eigen::Vector3d(2.5, -20.0, -20.0), Eigen::Vector3d(2.7, 20.0, 20.0), materials::wall);
  const auto depth = render_exact_depth(scene, level_camera(), SensorModel{});
  for (float z : depth) ASSERT_NEAR(z, 2.5, 1e-9);
}

TEST(SynthGeometry, GlassGivesNoReturn) {
  Scene scene;
  scene.add_box(Eigen::Vector3d(4.0, -20.0, -20.0), Eigen::Vector3d(4.2, 20.0, 20.0), materials::wall);
  // A 1 m pane 2 m ahead covers the centre of the image.
  scene.add_box(Eigen::Vector3d(2.0, -0.5, 0.55), Eigen::Vector3d(2.01, 0.5, 1.55), materials::glass);
  std::mt19937_64 rng(1);
  const Frame f = render(scene, level_camera(), SensorModel{}, rng);
  int glass_returns = 0, wall_returns = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const float z = f.points[static_cast<std::size_t>(v) * 640 + u].z();
      const bool behind_glass = std::abs(u - 319.5) < 120 && std::abs(v - 239.5) < 110;  // well inside the pane
      if (behind_glass && std::isfinite(z)) ++glass_returns;
      if (!behind_glass && std::isfinite(z) && std::abs(z - 4.0) < 0.2) ++wall_returns;
    }
  EXPECT_EQ(glass_returns, 0);
  EXPECT_GT(wall_returns, 100000);
}

// The door leaf's points, in the door's wall frame F, lie on a line through the hinge at the
// opening angle.
double measured_leaf_angle(const World& world, double angle_deg, const SensorModel& sensor) {
  const ObjectSetup& door = world.object("door_101");
  std::mt19937_64 rng(3);
  FrameRequest req;
  req.object = door.id;
  req.label = "open_45";
  req.state = sample_state(door, "open_45", Split::test, rng);
  req.state->angle_deg = angle_deg;
  req.state->W_T_O = door_leaf_pose(door.W_T_F, angle_deg);
  req.sensor = sensor;
  req.person_probability = 0.0;
  req.clutter_probability = 0.0;
  const SynthFrame f = render_object_frame(world, req);
  const Eigen::Isometry3d F_T_W = door.W_T_F.inverse();
  const Eigen::Vector2d hinge(-0.40, 0.16);
  std::vector<Eigen::Vector2d> leaf;
  for (const auto& p_W : world_points(f.frame, f.truth.sensor_pose)) {
    const Eigen::Vector3d p = F_T_W * p_W;
    const double r = (p.head<2>() - hinge).norm();
    if (p.z() > 0.3 && p.z() < 1.8 && p.y() > 0.2 && r > 0.15 && r < 0.75) leaf.push_back(p.head<2>());
  }
  if (leaf.size() < 200) return std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : leaf) mean += q;
  mean /= static_cast<double>(leaf.size());
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (const auto& q : leaf) C += (q - mean) * (q - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C);
  Eigen::Vector2d dir = es.eigenvectors().col(1);  // largest spread: along the leaf
  if (dir.y() < 0) dir = -dir;
  return std::atan2(dir.y(), dir.x()) * 180.0 / std::numbers::pi;
}

TEST(SynthGeometry, DoorLeafStandsAtItsAngle) {
  const World world = standard_world({"door"}, 1, 1);
  for (const double angle : {30.0, 50.0, 70.0, 85.0}) {
    EXPECT_NEAR(measured_leaf_angle(world, angle, SensorModel::ideal()), angle, 1.0) << "ideal sensor";
    EXPECT_NEAR(measured_leaf_angle(world, angle, SensorModel{}), angle, 3.0) << "Astra sensor";
  }
}

// Distance of p (in the box frame) from the surface of a box of half extents h.
double box_surface_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return std::abs(outside + inside);
}

TEST(SynthGeometry, BoxTruthPoseMatchesTheRenderedPoints) {
  const World world = standard_world({"box"}, 3, 5);
  const Eigen::Vector3d half(0.20, 0.15, 0.125);
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    for (const SensorModel& sensor : {SensorModel::ideal(), SensorModel{}}) {
      FrameRequest req;
      req.object = "box_401";
      req.label = "present";
      req.seed = seed;
      req.robot = "r2";
      req.sensor = sensor;
      req.person_probability = 0.0;
      req.clutter_probability = 0.0;
      const SynthFrame f = render_object_frame(world, req);
      ASSERT_TRUE(f.truth.state.W_T_O);
      const Eigen::Isometry3d O_T_W = f.truth.state.W_T_O->inverse();
      int near = 0, on_surface = 0;
      const double tolerance = sensor.noise_scale > 0 ? 0.04 : 0.002;
      for (const auto& p_W : world_points(f.frame, f.truth.sensor_pose)) {
        const Eigen::Vector3d p = O_T_W * p_W;
        if ((p.cwiseAbs() - half).maxCoeff() > 0.08 || p_W.z() < 0.03) continue;  // not near the box, or floor
        ++near;
        if (box_surface_distance(p, half) < tolerance) ++on_surface;
      }
      ASSERT_GT(near, 300) << "seed " << seed;
      EXPECT_GT(on_surface, 0.95 * near) << "seed " << seed;
    }
  }
}

TEST(SynthGeometry, FrameViewpointIsTheBelievedPoseTimesTheNominalMount) {
  const World world = standard_world({"door", "window"}, 3, 9);
  FrameRequest req;
  req.object = "window_201";
  req.label = "closed";
  req.robot = "r3";
  req.seed = 11;
  const SynthFrame f = render_object_frame(world, req);
  const Eigen::Isometry3d expected = f.truth.base_pose * world.robot("r3").R_T_S_nominal;
  EXPECT_TRUE(f.frame.W_T_S.isApprox(expected, 1e-9));
  // The frame was rendered elsewhere: localisation error and mount bias move the true sensor.
  EXPECT_GT((f.frame.W_T_S.translation() - f.truth.sensor_pose.translation()).norm(), 1e-4);
  EXPECT_LT((f.frame.W_T_S.translation() - f.truth.sensor_pose.translation()).norm(), 0.3);
}

TEST(SynthGeometry, RobotsHaveDifferentFixedMountBiases) {
  const World a = standard_world({"door"}, 3, 1);
  const World b = standard_world({"door"}, 3, 1);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(a.robots[i].R_T_S_true.isApprox(b.robots[i].R_T_S_true, 0.0));
  const double angle = rotation_angle_deg(a.robots[0].R_T_S_true.linear(), a.robots[1].R_T_S_true.linear());
  EXPECT_GT(angle, 0.05);
  EXPECT_LT(angle, 8.0);
}

TEST(SynthGeometry, ThinAndDarkThingsLoseReturns) {
  // A 28 mm chair leg 3 m away keeps fewer of its pixels than a wall beside it.
  Scene scene;
  Eigen::Isometry3d leg = Eigen::Isometry3d::Identity();
  leg.translation() = Eigen::Vector3d(3.0, 0.0, 1.05);
  scene.add_cylinder(leg, 0.014, 1.0, materials::metal);
  scene.add_box(Eigen::Vector3d(6.0, -20.0, -20.0), Eigen::Vector3d(6.2, 20.0, 20.0), materials::wall);
  const SensorModel s;
  const auto exact = render_exact_depth(scene, level_camera(), s);
  std::mt19937_64 rng(5);
  const Frame f = render(scene, level_camera(), s, rng);
  int leg_pixels = 0, leg_returns = 0;
  for (std::size_t i = 0; i < exact.size(); ++i)
    if (exact[i] < 4.0) {
      ++leg_pixels;
      if (std::isfinite(f.points[i].z()) && f.points[i].z() < 4.0) ++leg_returns;
    }
  ASSERT_GT(leg_pixels, 500);
  EXPECT_LT(leg_returns, 0.6 * leg_pixels);
  // A black surface at 4 m returns less than a white one.
  Scene dark, white;
  dark.add_box(Eigen::Vector3d(4.0, -20.0, -20.0), Eigen::Vector3d(4.2, 20.0, 20.0), materials::black_plastic);
  white.add_box(Eigen::Vector3d(4.0, -20.0, -20.0), Eigen::Vector3d(4.2, 20.0, 20.0), materials::wall);
  auto returns = [&](const Scene& sc) {
    std::mt19937_64 r(7);
    const Frame fr = render(sc, level_camera(), s, r);
    return std::count_if(fr.points.begin(), fr.points.end(), [](const auto& p) { return std::isfinite(p.z()); });
  };
  EXPECT_LT(returns(dark), 0.5 * returns(white));
}

}  // namespace
}  // namespace cbostm::synth
