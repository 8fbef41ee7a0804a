// The pose estimator against known truth: rotations recovered from clean and rendered views, a
// symmetric box reported nearest its reference, hinge angles, and "no pose" with a reason.
#include "scene_sampling.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/pose/pose_estimator.hpp>
#include <cbostm/synth/objects.hpp>
#include <cbostm/synth/render.hpp>
#include <cbostm/synth/scene.hpp>
#include <cbostm/synth/world.hpp>
#include <gtest/gtest.h>
#include <test_frames.hpp>

#include <algorithm>
#include <cstdio>
#include <numbers>
#include <random>

namespace cbostm {
namespace {

const Eigen::Vector3d kBox(0.40, 0.30, 0.25);

// What a camera at `eye` sees of a box at W_T_O, rendered with the simulator's Astra model.
std::vector<Eigen::Vector3f> rendered_box(const Eigen::Isometry3d& W_T_O, const Eigen::Vector3d& eye,
                                          std::uint64_t seed, const Eigen::Vector3d& size = kBox) {
  synth::Scene scene;
  synth::add_carton(scene, W_T_O, size);
  const Eigen::Isometry3d W_T_S = test::look_at(eye, W_T_O.translation());
  std::mt19937_64 rng(seed);
  const Frame f = synth::render(scene, W_T_S, synth::SensorModel{}, rng);
  AreaBox area;
  area.center = W_T_O.translation();
  area.size = Eigen::Vector3d::Constant(1.0);
  return crop_to_area(f.points, f.W_T_S, area);
}

// The reference's own points moved to W_T_O, the side facing `eye` only (no renderer, no noise).
std::vector<Eigen::Vector3f> visible_model(const PoseReference& ref, const Eigen::Isometry3d& W_T_O,
                                           const Eigen::Vector3d& eye) {
  std::vector<Eigen::Vector3f> out;
  for (std::size_t i = 0; i < ref.points.size(); ++i) {
    const Eigen::Vector3d p = W_T_O * ref.points[i].cast<double>();
    const Eigen::Vector3d n = W_T_O.linear() * ref.normals[i].cast<double>();
    if (n.dot(eye - p) > 0.0) out.push_back(p.cast<float>());
  }
  return out;
}

// A door at `W_T_F` opened `angle_deg`, seen from 2.7 m in front of it and a little aside.
Frame rendered_door(const Eigen::Isometry3d& W_T_F, double angle_deg, const synth::DoorGeometry& g, std::uint64_t seed) {
  synth::Scene scene;
  synth::add_door(scene, W_T_F, angle_deg, g);
  const Eigen::Isometry3d W_T_S = test::look_at(W_T_F * Eigen::Vector3d(0.6, -2.7, 1.05), W_T_F * Eigen::Vector3d(0, 0.3, 1.0));
  std::mt19937_64 rng(seed);
  return synth::render(scene, W_T_S, synth::SensorModel{}, rng);
}

TEST(PoseEstimator, RecoversKnownRotationsOfAnAsymmetricShape) {
  // An L of two boxes has no symmetry: every rotation is its own.
  synth::Scene scene;
  synth::add_carton(scene, pose_from_xyz_rpy_deg({0.0, 0.0, 0.0}, {0, 0, 0}), {0.5, 0.2, 0.2});
  synth::add_carton(scene, pose_from_xyz_rpy_deg({0.15, 0.2, 0.0}, {0, 0, 0}), {0.2, 0.2, 0.2});
  const PoseReference ref = test::sample_scene(scene, 0.005);
  const PoseEstimator estimator(ref);
  const Eigen::Vector3d eye(-2.5, -1.0, 1.5);
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(0, 0, 37), Eigen::Vector3d(20, -15, 120),
                                    Eigen::Vector3d(90, 10, -70), Eigen::Vector3d(-160, 40, 5)}) {
    const Eigen::Isometry3d truth = pose_from_xyz_rpy_deg({0.3, -0.2, 0.5}, rpy);
    const PoseResult r = estimator.estimate(visible_model(ref, truth, eye), eye);
    ASSERT_TRUE(r.ok()) << r.reason;
    const PoseError e = pose_error(r.pose->W_T_O, truth);
    EXPECT_LT(e.rotation_deg, 1.0) << "rpy " << rpy.transpose();
    EXPECT_LT(e.position_m, 0.005) << "rpy " << rpy.transpose();
    EXPECT_GT(r.pose->fitness, 0.95);
  }
}

TEST(PoseEstimator, RendersOfATiltedBoxAreRecoveredWithinTheIssueTolerance) {
  const PoseEstimator estimator(box_reference(kBox));
  const Eigen::Vector3d eye(-2.2, -0.8, 1.1);
  int k = 0;
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(0, 0, 25), Eigen::Vector3d(25, 0, -60),
                                    Eigen::Vector3d(90, 0, 10), Eigen::Vector3d(15, 30, 140)}) {
    const Eigen::Isometry3d truth = pose_from_xyz_rpy_deg({0.0, 0.0, 0.3}, rpy);
    const PoseResult r = estimator.estimate(rendered_box(truth, eye, 10 + k++), eye);
    ASSERT_TRUE(r.ok()) << r.reason;
    const PoseError e = pose_error(r.pose->W_T_O, truth, estimator.reference().symmetries);
    EXPECT_LT(e.rotation_deg, 5.0) << "rpy " << rpy.transpose();
    EXPECT_LT(e.position_m, 0.03) << "rpy " << rpy.transpose();
  }
}

// A box lying on the floor, seen from a robot's camera (1.05 m up, 2.8 m away), cropped by an area
// that starts 3 cm above the floor, as a site file would draw it. `floor_pitch_deg` tilts the floor
// as a 1 deg mount error makes the believed world do, so that it fills the bottom of the crop.
struct FloorBoxView {
  std::vector<Eigen::Vector3f> crop;
  Eigen::Vector3d eye;
  AreaBox area;
};
FloorBoxView box_on_floor(const Eigen::Isometry3d& W_T_O, std::uint64_t seed, double floor_pitch_deg = 0.0) {
  synth::Scene scene;
  synth::add_carton(scene, W_T_O, kBox);
  const double lift = floor_pitch_deg == 0.0 ? 0.0 : 0.02;  // a tilted floor crosses z = 0 under the box
  scene.add_box(pose_from_xyz_rpy_deg({0.0, 0.0, lift - 0.01}, {0.0, floor_pitch_deg, 0.0}), {6.0, 6.0, 0.02},
                synth::materials::floor);
  FloorBoxView v;
  v.eye = Eigen::Vector3d(-2.8, 0.3, 1.05);
  std::mt19937_64 rng(seed);
  const Frame f = synth::render(scene, test::look_at(v.eye, Eigen::Vector3d(0.0, 0.0, 0.2)), synth::SensorModel{}, rng);
  v.area.center = Eigen::Vector3d(0.0, 0.0, 0.33);
  v.area.size = Eigen::Vector3d(1.2, 1.2, 0.6);
  v.crop = crop_to_area(f.points, f.W_T_S, v.area);
  return v;
}

TEST(PoseEstimator, BoxLyingOnAnyFaceKeepsItsEdgesApart) {
  // The bottom edge is hidden under the area's floor clearance, so the box lying on another face
  // explains the seen points almost as well; the 0.40, 0.30 and 0.25 m edges must still come out apart.
  const PoseEstimator estimator(box_reference(kBox));
  int k = 0;
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(90, 0, 30), Eigen::Vector3d(-90, 0, -142), Eigen::Vector3d(0, 90, -86),
                                    Eigen::Vector3d(90, 0, 5), Eigen::Vector3d(0, 0, 38), Eigen::Vector3d(0, 90, 20)}) {
    const Eigen::Matrix3d R = pose_from_xyz_rpy_deg({0, 0, 0}, rpy).linear();
    const double half_height = 0.5 * (R.cwiseAbs() * kBox).z();  // resting on the floor
    const Eigen::Isometry3d truth = pose_from_xyz_rpy_deg({0.0, 0.0, half_height}, rpy);
    const FloorBoxView v = box_on_floor(truth, 40 + k++);
    const PoseResult r = estimator.estimate(v.crop, v.eye, v.area);
    ASSERT_TRUE(r.ok()) << r.reason;
    const PoseError e = pose_error(r.pose->W_T_O, truth, estimator.reference().symmetries);
    EXPECT_LT(e.rotation_deg, 5.0) << "rpy " << rpy.transpose();
    EXPECT_LT(e.position_m, 0.02) << "rpy " << rpy.transpose();
  }
}

TEST(PoseEstimator, SimulatedFramesThatNeedTheViewCoverage) {
  // Two frames of tests/pose/pose_eval (seed 1: frames 55 and 104) that the seen points alone fit
  // with two edges swapped (89 and 119 deg off); what that pose would have shown the camera and was
  // not seen rules it out. The states are replayed from the same random sequence.
  const synth::World world = synth::standard_world();
  const synth::ObjectSetup& box = world.object("box_401");
  const PoseEstimator estimator(box_reference(kBox, 0.005, box.W_T_F));
  std::mt19937_64 rng(1);
  for (int i = 1; i <= 104; ++i) {
    const synth::ObjectState state = synth::sample_state(box, "present", synth::Split::test, rng);
    if (i != 55 && i != 104) continue;
    const synth::SynthFrame f = test::render_state(world, box, state, 100000 + static_cast<std::uint64_t>(i));
    const Eigen::Isometry3d& W_T_S = f.truth.sensor_pose;
    const PoseResult r = estimator.estimate(crop_to_area(f.frame.points, W_T_S, box.area), W_T_S.translation(), box.area);
    ASSERT_TRUE(r.ok()) << "frame " << i << ": " << r.reason;
    EXPECT_LT(pose_error(r.pose->W_T_O, *f.truth.state.W_T_O, estimator.reference().symmetries).rotation_deg, 5.0)
        << "frame " << i;
  }
}

TEST(PoseEstimator, TiltedFloorFillingTheCropIsLeftOut) {
  const PoseEstimator estimator(box_reference(kBox));
  const Eigen::Isometry3d truth = pose_from_xyz_rpy_deg({0.0, 0.0, 0.125}, {0, 0, 25});
  const FloorBoxView v = box_on_floor(truth, 7, -3.0);  // the floor rises from -1 to +5 cm across the crop
  const PoseResult r = estimator.estimate(v.crop, v.eye, v.area);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_GT(r.support_points, r.points / 2) << "the floor should be a large share of the crop here";
  const PoseError e = pose_error(r.pose->W_T_O, truth, estimator.reference().symmetries);
  EXPECT_LT(e.rotation_deg, 3.0);
  EXPECT_LT(e.position_m, 0.03);
}

TEST(PoseEstimator, SymmetricBoxIsReportedNearestTheReference) {
  // Turned by 175 deg about z, the box looks as if turned by -5 deg: the estimate must be the -5.
  PoseReference ref = box_reference(kBox);
  EXPECT_EQ(ref.symmetries.size(), 3u);  // half turns about x, y and z
  const Eigen::Isometry3d truth = pose_from_xyz_rpy_deg({1.0, 0.5, 0.125}, {0, 0, 175});
  const PoseResult r = PoseEstimator(ref).estimate(visible_model(ref, truth, {-2.0, 0.3, 1.2}));
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NEAR(rpy_deg_from_rotation(r.pose->W_T_O.linear()).z(), -5.0, 1.0);
  EXPECT_EQ(r.equivalent.size(), 4u);
  EXPECT_LT(pose_error(r.pose->W_T_O, truth, ref.symmetries).rotation_deg, 1.0);
  // Without the symmetry rule the plain error is the 180 deg it cannot see.
  EXPECT_GT(pose_error(r.pose->W_T_O, truth).rotation_deg, 170.0);
}

TEST(PoseEstimator, CubeHasTwentyFourEquivalentOrientations) {
  EXPECT_EQ(box_reference({0.3, 0.3, 0.3}).symmetries.size(), 23u);
  EXPECT_EQ(box_reference({0.3, 0.3, 0.5}).symmetries.size(), 7u);
}

TEST(PoseEstimator, NearlyEmptyCropGivesNoPoseWithAReason) {
  const PoseEstimator estimator(box_reference(kBox));
  const PoseResult none = estimator.estimate({});
  EXPECT_FALSE(none.ok());
  EXPECT_NE(none.reason.find("too few points"), std::string::npos) << none.reason;
  std::vector<Eigen::Vector3f> few;
  for (int i = 0; i < 12; ++i) few.emplace_back(0.02f * i + 0.005f, 0.0f, 0.205f);
  few.emplace_back(std::nanf(""), 0.0f, 0.0f);
  const PoseResult r = estimator.estimate(few);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("too few points: 12"), std::string::npos) << r.reason;
}

TEST(PoseEstimator, SomethingElseInTheCropGivesFitnessTooLow) {
  // A sphere is not the box: no orientation explains it, and the estimator must say so.
  std::vector<Eigen::Vector3f> sphere;
  for (int i = 0; i < 2000; ++i) {
    const double z = -1.0 + 2.0 * (i + 0.5) / 2000.0, a = i * 2.399963;
    const double r = std::sqrt(1.0 - z * z);
    sphere.emplace_back(0.6f * static_cast<float>(r * std::cos(a)), 0.6f * static_cast<float>(r * std::sin(a)),
                        0.6f * static_cast<float>(z));
  }
  const PoseResult r = PoseEstimator(box_reference(kBox)).estimate(sphere);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("fitness too low"), std::string::npos) << r.reason;
}

TEST(PoseEstimator, IsDeterministic) {
  const PoseEstimator estimator(box_reference(kBox));
  const auto pts = rendered_box(pose_from_xyz_rpy_deg({0, 0, 0.2}, {10, 5, 33}), {-2.5, 0.4, 1.2}, 3);
  const PoseResult a = estimator.estimate(pts), b = estimator.estimate(pts);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(a.pose->W_T_O.isApprox(b.pose->W_T_O, 0.0));
}

TEST(HingeAngle, IsTheTurnAboutTheAxisWithItsSign) {
  const Hinge up{{1.0, 2.0, 0.0}, {0, 0, 1}, {}};
  const Eigen::Isometry3d closed = pose_from_xyz_rpy_deg({1.0, 2.0, 0.0}, {0, 0, 90});
  const Eigen::Isometry3d open = pose_from_xyz_rpy_deg({1.0, 2.0, 0.0}, {0, 0, 121});
  EXPECT_NEAR(hinge_angle_deg(open, closed, up), 31.0, 1e-9);
  EXPECT_NEAR(hinge_angle_deg(open, closed, Hinge{up.point, {0, 0, -1}, {}}), -31.0, 1e-9);
  // A tilt off the axis does not count as opening.
  const Eigen::Isometry3d tilted = pose_from_xyz_rpy_deg({1.0, 2.0, 0.0}, {2, 1, 121});
  EXPECT_NEAR(hinge_angle_deg(tilted, closed, up), 31.0, 0.1);
}

TEST(HingeAngle, DoorLeafAngleFromRenderedFrames) {
  const synth::DoorGeometry g;
  const Eigen::Isometry3d W_T_F = pose_from_xyz_rpy_deg({2.0, 0.0, 0.0}, {0, 0, 0});
  PoseReference ref = test::door_leaf_reference(true);
  ref.W_T_O = synth::door_leaf_pose(W_T_F, 0.0, g);
  const Hinge hinge{ref.W_T_O.translation(), Eigen::Vector3d::UnitZ(), {}};
  PoseOptions options;
  options.hinge = HingeConstraint{hinge};
  options.min_fitness = 0.25;  // the crop holds the door frame too
  const PoseEstimator estimator(ref, options);
  int k = 0;
  for (double truth : {0.0, 7.0, 31.0, 58.0, 88.0}) {
    const Frame f = rendered_door(W_T_F, truth, g, 100 + static_cast<std::uint64_t>(k++));
    AreaBox area;
    area.center = W_T_F * Eigen::Vector3d(0.03, 0.40, 1.125);
    area.size = {1.3, 1.3, 2.15};
    const PoseResult r = estimator.estimate(crop_to_area(f.points, f.W_T_S, area));
    ASSERT_TRUE(r.ok()) << r.reason;
    ASSERT_TRUE(r.pose->angle_deg.has_value());
    EXPECT_NEAR(*r.pose->angle_deg, truth, 2.0);
    EXPECT_NEAR(hinge_angle_deg(r.pose->W_T_O, ref.W_T_O, hinge), *r.pose->angle_deg, 1e-6);
  }
}

// Simulated frames of the hall's door, registered by the robot's BELIEVED pose (localisation noise
// of 3 cm and 1.5 deg per stop, plus each robot's mount bias): fitted against the site's hinge the
// opening is off by the frame's error; measured against the wall beside the leaf it is not.
TEST(HingeAngle, AgainstTheWallSurvivesTheBelievedSensorPose) {
  const synth::World world = synth::standard_world();
  const synth::ObjectSetup& door = world.object("door_101");
  const test::HingedDoor hinged = test::hinged_door(door);
  const PoseReference& ref = hinged.reference;
  const Hinge& hinge = hinged.hinge;
  PoseOptions options;
  options.min_fitness = 0.25;
  options.hinge = HingeConstraint{hinge};
  const PoseEstimator against_wall(ref, options);
  options.hinge->angle_from_wall = false;
  const PoseEstimator against_hinge(ref, options);

  std::vector<double> wall_error, hinge_error;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(0.0, 90.0);
  for (int i = 0; i < 16; ++i) {
    const synth::ObjectState st = hinged.opened(door, angle(rng));
    const synth::SynthFrame f = test::render_state(world, door, st, 7000 + static_cast<std::uint64_t>(i));
    const std::vector<Eigen::Vector3f> crop = crop_to_area(f.frame.points, f.frame.W_T_S, door.area);  // believed
    const PoseResult w = against_wall.estimate(crop);
    ASSERT_TRUE(w.ok()) << "frame " << i << ": " << w.reason;
    EXPECT_TRUE(w.angle_from_wall) << "frame " << i << ": " << w.wall_reason;
    wall_error.push_back(std::abs(*w.pose->angle_deg - st.angle_deg));
    EXPECT_NEAR(hinge_angle_deg(w.pose->W_T_O, ref.W_T_O, hinge), *w.pose->angle_deg, 1e-6);
    const PoseResult h = against_hinge.estimate(crop);
    hinge_error.push_back(h.ok() ? std::abs(*h.pose->angle_deg - st.angle_deg) : 90.0);
  }
  std::sort(wall_error.begin(), wall_error.end());
  std::sort(hinge_error.begin(), hinge_error.end());
  EXPECT_LT(wall_error[8], 1.0);    // median
  EXPECT_LT(wall_error[14], 3.0);   // all but the worst
  EXPECT_GT(hinge_error[8], 2.0 * wall_error[8]) << "the believed pose should hurt the fit against the hinge";
}

// The hall's door measured as `cboscan` does: hinge-constrained, the opening against the wall.
PoseEstimator against_the_wall(const test::HingedDoor& hinged) {
  PoseOptions options;
  options.min_fitness = 0.25;
  options.hinge = HingeConstraint{hinged.hinge};
  return PoseEstimator(hinged.reference, options);
}

// A door ajar, at the 320x240 of the patrol run: a closed door and one 11 deg ajar are told apart
// by the measured opening alone (the labels' edge is 11.25 deg). The area holds little more of the
// wall than the door's frame; with_wall_context gives the wall beside it its length.
TEST(HingeAngle, SmallOpeningsAreMeasuredAgainstTheWallBesideTheDoor) {
  const synth::World world = synth::standard_world();
  const synth::ObjectSetup& door = world.object("door_101");
  const test::HingedDoor hinged = test::hinged_door(door);
  const PoseEstimator estimator = against_the_wall(hinged);
  synth::SensorModel sensor;
  sensor.width = 320;
  sensor.height = 240;

  std::vector<double> context_error, area_error;
  std::uint64_t seed = 9100;
  for (double truth : {0.0, 0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0, 18.0, 20.0}) {
    for (int k = 0; k < 3; ++k) {
      const synth::ObjectState st = hinged.opened(door, truth);
      const synth::SynthFrame f = test::render_state(world, door, st, seed++, sensor);
      const Eigen::Isometry3d& W_T_S = f.frame.W_T_S;  // believed
      const PoseResult c = estimator.estimate(crop_to_area(f.frame.points, W_T_S, with_wall_context(door.area)),
                                              std::nullopt, door.area);
      ASSERT_TRUE(c.ok()) << truth << " deg: " << c.reason;
      EXPECT_TRUE(c.angle_from_wall) << truth << " deg: " << c.wall_reason;
      context_error.push_back(std::abs(*c.pose->angle_deg - truth));
      const PoseResult a = estimator.estimate(crop_to_area(f.frame.points, W_T_S, door.area), std::nullopt, door.area);
      area_error.push_back(a.ok() ? std::abs(*a.pose->angle_deg - truth) : 90.0);
    }
  }
  std::sort(context_error.begin(), context_error.end());
  std::sort(area_error.begin(), area_error.end());
  const std::size_t n = context_error.size();
  // Measured: 1.11 / 2.28 deg with the wall beside the door, 1.47 / 6.82 deg within the area (0.97 /
  // 2.16 and 1.22 / 5.34 before the leaf was refitted away from its hinge, which at 320x240 leaves
  // fewer points on it).
  EXPECT_LT(context_error[n / 2], 1.25) << "median";
  EXPECT_LT(context_error[n * 9 / 10], 3.0) << "90th percentile";
  EXPECT_LT(context_error[n * 9 / 10], area_error[n * 9 / 10]) << "the wall beside the door should help";
  std::printf("opening error, median / 90th percentile: %.2f / %.2f deg with the wall beside the door, "
              "%.2f / %.2f deg within the area\n",
              context_error[n / 2], context_error[n * 9 / 10], area_error[n / 2], area_error[n * 9 / 10]);
}

// A door opened a few degrees, seen from its off-centre stop at 640x480 through the TRUE sensor pose:
// the hinge-side jamb hides the leaf next to the hinge and the pixels along that edge mix the jamb's
// depth with the leaf's. Fitted on them too, the leaf was turned towards the wall; refitted away
// from the hinge, it is not.
TEST(HingeAngle, SmallOpeningsAreNotPulledTowardsTheWall) {
  const synth::World world = synth::standard_world();
  const synth::ObjectSetup& door = world.object("door_101");
  const test::HingedDoor hinged = test::hinged_door(door);
  const PoseEstimator estimator = against_the_wall(hinged);

  std::vector<double> sorted;  // signed errors
  std::uint64_t seed = 9400;
  for (double truth : {0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 11.5}) {
    for (int k = 0; k < 2; ++k) {
      const synth::ObjectState st = hinged.opened(door, truth);
      const synth::SynthFrame f = test::render_state(world, door, st, seed++);
      const Eigen::Isometry3d& W_T_S = f.truth.sensor_pose;
      const PoseResult r = estimator.estimate(crop_to_area(f.frame.points, W_T_S, with_wall_context(door.area)),
                                              std::nullopt, door.area);
      ASSERT_TRUE(r.ok()) << truth << " deg: " << r.reason;
      ASSERT_TRUE(r.angle_from_wall) << truth << " deg: " << r.wall_reason;
      sorted.push_back(*r.pose->angle_deg - truth);
    }
  }
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  // Measured: median +0.05 deg, all within -0.10..+0.14 (fitted on all its points: median -0.39,
  // -0.64..-0.10).
  EXPECT_LT(std::abs(median), 0.15) << "signed median";
  EXPECT_GT(sorted.front(), -0.3) << "most negative";
  EXPECT_LT(sorted.back(), 0.3) << "most positive";
  std::printf("signed opening error under 12 deg: median %+.2f, %+.2f .. %+.2f deg\n", median, sorted.front(),
              sorted.back());
}

TEST(HingeAngle, WithoutTheWallInViewTheFitAgainstTheHingeIsKeptAndSaysWhy) {
  const synth::DoorGeometry g;
  const Eigen::Isometry3d W_T_F = pose_from_xyz_rpy_deg({2.0, 0.0, 0.0}, {0, 0, 0});
  PoseReference ref = test::door_leaf_reference(true);
  ref.W_T_O = synth::door_leaf_pose(W_T_F, 0.0, g);
  PoseOptions options;
  options.hinge = HingeConstraint{Hinge{ref.W_T_O.translation(), Eigen::Vector3d::UnitZ(), {}}};
  options.min_fitness = 0.25;
  const PoseEstimator estimator(ref, options);
  const Frame f = rendered_door(W_T_F, 31.0, g, 3);
  // A crop of the leaf's swing alone: no wall beyond its reach, none above it.
  AreaBox area;
  area.center = W_T_F * Eigen::Vector3d(0.45, 0.45, 1.0);
  area.size = {0.85, 0.85, 1.8};
  const PoseResult r = estimator.estimate(crop_to_area(f.points, f.W_T_S, area));
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_FALSE(r.angle_from_wall);
  EXPECT_NE(r.wall_reason.find("wall"), std::string::npos) << r.wall_reason;
  EXPECT_NEAR(*r.pose->angle_deg, 31.0, 2.0);
}

// Points made in code: the leaf reference hung at the origin (hinge along z, closed leaf along +x,
// opening towards +y), a wall beside and above it, and in the leaf's region either the leaf turned
// 30 deg or, with the leaf hidden, a scatter of clutter that holds no plane.
TEST(HingeAngle, LeafRegionOfClutterGivesNoPoseAndTheLeafGivesItsAngle) {
  PoseReference ref = test::door_leaf_reference(true);
  ref.W_T_O = Eigen::Isometry3d::Identity();
  PoseOptions options;
  options.hinge = HingeConstraint{Hinge{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), {}}};
  options.min_fitness = 0.25;
  const PoseEstimator estimator(ref, options);
  float reach = 0.0F, top = 0.0F;
  for (const auto& p : ref.points) {
    reach = std::max(reach, p.head<2>().norm());
    top = std::max(top, p.z());
  }
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  std::vector<Eigen::Vector3f> wall;
  for (int i = 0; i < 6000; ++i) {  // beside the leaf on both sides, and above it
    const float z = 0.1F + 2.2F * u(rng);
    const float x = i % 3 == 0 ? -0.25F + 0.18F * u(rng) : (i % 3 == 1 ? reach + 0.08F + 0.15F * u(rng) : reach * u(rng));
    wall.emplace_back(x, 0.004F * (u(rng) - 0.5F), i % 3 == 2 ? top + 0.06F + 0.1F * u(rng) : z);
  }
  std::vector<Eigen::Vector3f> clutter = wall;
  for (int i = 0; i < 8000; ++i)  // boxes and bags: filling the leaf's region, on no plane
    clutter.emplace_back(0.15F + 0.6F * u(rng), 0.05F + 0.6F * u(rng), 0.3F + 1.5F * u(rng));
  const PoseResult hidden = estimator.estimate(clutter);
  EXPECT_FALSE(hidden.ok());
  EXPECT_NE(hidden.reason.find("leaf not seen"), std::string::npos) << hidden.reason;

  std::vector<Eigen::Vector3f> open = wall;
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(30.0F * std::numbers::pi_v<float> / 180.0F, Eigen::Vector3f::UnitZ())
                                   .toRotationMatrix();
  for (std::size_t i = 0; i < ref.points.size(); i += 3)
    if (ref.normals[i].y() < -0.5F) open.push_back(turn * ref.points[i]);  // the face towards -y, as seen
  const PoseResult r = estimator.estimate(open);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_TRUE(r.angle_from_wall) << r.wall_reason;
  EXPECT_NEAR(*r.pose->angle_deg, 30.0, 1.0);
}

TEST(PoseReference, RecordedReferenceFindsItsOwnRecordingAndATurnOfIt) {
  // A reference recorded from a frame (world points, no normals), then the box turned by 10 deg.
  const Eigen::Isometry3d W_T_O = pose_from_xyz_rpy_deg({0.0, 0.0, 0.125}, {0, 0, 20});
  const Eigen::Vector3d eye(-2.0, -0.5, 1.2);
  const PoseReference ref = reference_from_world_points(rendered_box(W_T_O, eye, 1), W_T_O, "recorded");
  PoseOptions options;
  options.search = RotationSearch::nearby;
  const PoseEstimator estimator(ref, options);
  const Eigen::Isometry3d turned = pose_from_xyz_rpy_deg({0.0, 0.0, 0.125}, {0, 0, 30});
  const PoseResult r = estimator.estimate(rendered_box(turned, eye, 2));
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NEAR(rotation_angle_deg(W_T_O.linear(), r.pose->W_T_O.linear()), 10.0, 2.0);
}

TEST(PoseReference, BadInputIsRefusedWithAMessage) {
  EXPECT_THROW((void)box_reference({0.4, 0.0, 0.2}), Error);
  PoseReference tiny;
  tiny.points = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(PoseEstimator{tiny}, Error);
  PoseOptions bad;
  bad.voxel = 0.0;
  EXPECT_THROW((PoseEstimator{box_reference(kBox), bad}), Error);
  EXPECT_THROW((void)read_reference_cloud("/nonexistent/ref.pcd"), Error);
}

}  // namespace
}  // namespace cbostm
