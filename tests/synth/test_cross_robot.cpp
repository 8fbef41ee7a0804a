// Cross-robot datasets (issue 16): which robots make each split, and a mount that drifts over the
// dataset as a loosening bracket would move it.
#include <cbostm/core/error.hpp>
#include <cbostm/synth/dataset.hpp>
#include <cbostm/synth/mount_drift.hpp>

#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace cbostm::synth {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

DatasetOptions tiny(const fs::path& out) {
  DatasetOptions o;
  o.out = out;
  o.seed = 9;
  o.train = 3;
  o.test = 2;
  o.scenes = {"window"};
  o.robots = 3;
  o.sensor.width = 80;
  o.sensor.height = 60;
  return o;
}

// The robots whose frames are under DIR/<split>, from the frame names <robot>_<n>.pcd.
std::set<std::string> robots_in(const fs::path& split) {
  std::set<std::string> robots;
  for (const auto& e : fs::recursive_directory_iterator(split))
    if (e.path().extension() == ".pcd") robots.insert(e.path().stem().string().substr(0, 2));
  return robots;
}

TEST(SynthCrossRobot, TrainAndTestRobotsMakeTheirSplitsOnly) {
  const test::TempDir tmp;
  DatasetOptions o = tiny(tmp / "xr");
  o.train_robots = {"r1"};
  o.test_robots = {"r2", "r3"};
  write_dataset(o);
  EXPECT_EQ(robots_in(tmp / "xr/train"), (std::set<std::string>{"r1"}));
  EXPECT_EQ(robots_in(tmp / "xr/test"), (std::set<std::string>{"r2", "r3"}));
  // With one train robot it still takes every set-up of a label in turn (three open windows).
  EXPECT_TRUE(fs::exists(tmp / "xr/train/window_201/open/r1_000001.pcd"));
  EXPECT_TRUE(fs::exists(tmp / "xr/train/window_201/open/r1_000002.pcd"));
  const std::string info = slurp(tmp / "xr/synth.yaml");
  EXPECT_NE(info.find("train_robots: [r1]\n"), std::string::npos) << info;
  EXPECT_NE(info.find("test_robots: [r2, r3]\n"), std::string::npos) << info;
}

TEST(SynthCrossRobot, UnknownOrRepeatedRobotsAreRefusedByName) {
  const test::TempDir tmp;
  DatasetOptions o = tiny(tmp / "a");
  o.test_robots = {"r4"};
  try {
    write_dataset(o);
    FAIL() << "r4 of 3 robots accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--test-robots: no robot 'r4' (robots r1..r3)"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(tmp / "a"));  // refused before anything was written
  o.out = tmp / "b";
  o.test_robots = {};
  o.train_robots = {"r2", "r2"};
  EXPECT_THROW(write_dataset(o), Error);
}

TEST(SynthCrossRobot, DriftMovesTheMountByTheGivenAmountAtTheLastFrame) {
  const World world = standard_world({"door"}, 2, 3);
  const RobotSetup& r = world.robot("r2");
  MountDrift drift;
  drift.xyz = 0.04;
  drift.rpy_deg = 3.0;
  const Eigen::Isometry3d start = drifted_mount(r, 3, drift, 0.0);
  EXPECT_TRUE(start.isApprox(r.R_T_S_true, 1e-12));
  const Eigen::Isometry3d end = drifted_mount(r, 3, drift, 1.0);
  EXPECT_NEAR((end.translation() - r.R_T_S_true.translation()).norm(), 0.04, 1e-12);
  const double angle = Eigen::AngleAxisd(end.linear() * r.R_T_S_true.linear().transpose()).angle();
  EXPECT_NEAR(angle * 180.0 / M_PI, 3.0, 1e-9);
  // Half way, half of it; and another robot drifts another way.
  EXPECT_NEAR((drifted_mount(r, 3, drift, 0.5).translation() - r.R_T_S_true.translation()).norm(), 0.02, 1e-12);
  const RobotSetup& r1 = world.robot("r1");
  const Eigen::Vector3d d1 = drifted_mount(r1, 3, drift, 1.0).translation() - r1.R_T_S_true.translation();
  const Eigen::Vector3d d2 = end.translation() - r.R_T_S_true.translation();
  EXPECT_LT(d1.normalized().dot(d2.normalized()), 0.999);
}

TEST(SynthCrossRobot, AFrameRenderedWithAnotherMountIsSeenFromIt) {
  // The same frame seed puts the robot at the same true stop: the true sensor poses differ by the
  // mounts alone, and the believed VIEWPOINT not at all.
  const World world = standard_world({"door"}, 1, 5);
  FrameRequest req;
  req.object = "door_101";
  req.label = "open_45";
  req.seed = 77;
  req.sensor.width = 80;
  req.sensor.height = 60;
  const SynthFrame a = render_object_frame(world, req);
  const Eigen::Isometry3d moved = drifted_mount(world.robot("r1"), 5, {.xyz = 0.05, .rpy_deg = 4.0}, 1.0);
  req.R_T_S_true = moved;
  const SynthFrame b = render_object_frame(world, req);
  const Eigen::Isometry3d W_T_R_true = a.truth.sensor_pose * world.robot("r1").R_T_S_true.inverse();
  EXPECT_TRUE(b.truth.sensor_pose.isApprox(W_T_R_true * moved, 1e-9));
  EXPECT_TRUE(a.frame.W_T_S.isApprox(b.frame.W_T_S, 1e-12));
}

TEST(SynthCrossRobot, ADriftingDatasetStartsAsTheStillOneAndEndsElsewhere) {
  const test::TempDir tmp;
  DatasetOptions still = tiny(tmp / "still");
  DatasetOptions moving = tiny(tmp / "moving");
  moving.mount_drift = {.xyz = 0.05, .rpy_deg = 5.0};
  write_dataset(still);
  write_dataset(moving);
  const std::string first = "train/window_201/open/r1_000000.pcd";
  EXPECT_EQ(slurp(tmp / "still" / first), slurp(tmp / "moving" / first));
  const std::string last = "test/window_201/closed/r2_000009.pcd";  // 6 train + 4 test frames
  ASSERT_TRUE(fs::exists(tmp / "moving" / last));
  EXPECT_NE(slurp(tmp / "still" / last), slurp(tmp / "moving" / last));
  EXPECT_NE(slurp(tmp / "moving/synth.yaml").find("final_sensor_mounts:"), std::string::npos);
  DatasetOptions bad = tiny(tmp / "bad");
  bad.mount_drift = {.xyz = 2.0};
  EXPECT_THROW(write_dataset(bad), Error);
}

}  // namespace
}  // namespace cbostm::synth
