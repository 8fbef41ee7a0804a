// Which time and robot a frame has, and the order the patrol takes frames in.
#include <cbostm/core/error.hpp>
#include <cbostm/map/patrol_input.hpp>

#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace {

using cbostm::StampSource;

TEST(PatrolInput, TimesInFileNames) {
  const auto iso = cbostm::stamp_from_file_name("data/frame_20121214T142255.814212.pcd");
  ASSERT_TRUE(iso);
  EXPECT_NEAR(*iso, 1355494975.814212, 1e-5);
  EXPECT_DOUBLE_EQ(*cbostm::stamp_from_file_name("r1_1765540800.250.pcd"), 1765540800.25);
  EXPECT_DOUBLE_EQ(*cbostm::stamp_from_file_name("stream/r2/1765540860.000.pcd"), 1765540860.0);
  EXPECT_DOUBLE_EQ(*cbostm::stamp_from_file_name("robot_7_1765540800.pcd"), 1765540800.0);
  EXPECT_FALSE(cbostm::stamp_from_file_name("f0.pcd"));
  EXPECT_FALSE(cbostm::stamp_from_file_name("r1_000012.pcd")) << "a frame counter is not a time";
  EXPECT_FALSE(cbostm::stamp_from_file_name("r1_1765540800x.pcd"));
}

TEST(PatrolInput, SidecarFirstThenFileNameThenMtime) {
  cbostm::test::TempDir dir;
  dir.write("a/r1_1765540800.000.pcd", "x");
  dir.write("a/r1_1765540800.000.truth.yaml",
            "object: ext_1\nlabel: missing\nrobot: r2\nstamp: 1765549999.5\n"
            "base_pose: { xyz: [1, 2, 0], rpy: [0, 0, 90] }\nsensor_pose: { xyz: [0, 0, 0], rpy: [0, 0, 0] }\n");
  auto info = cbostm::read_patrol_frame_info(dir / "a/r1_1765540800.000.pcd");
  EXPECT_EQ(info.stamp_source, StampSource::sidecar);
  EXPECT_DOUBLE_EQ(info.stamp, 1765549999.5);
  EXPECT_EQ(info.robot, "r2");
  EXPECT_EQ(info.truth_object, "ext_1");
  EXPECT_EQ(info.truth_label, "missing");
  ASSERT_TRUE(info.base_pose);
  EXPECT_NEAR(info.base_pose->translation().y(), 2.0, 1e-12);

  dir.write("b/r1_1765540800.000.pcd", "x");
  dir.write("b/r1_1765540800.000.yaml", "robot: r3\n");  // a plain sidecar without a stamp
  info = cbostm::read_patrol_frame_info(dir / "b/r1_1765540800.000.pcd");
  EXPECT_EQ(info.stamp_source, StampSource::file_name);
  EXPECT_DOUBLE_EQ(info.stamp, 1765540800.0);
  EXPECT_EQ(info.robot, "r3");

  dir.write("c/scan.pcd", "x");
  info = cbostm::read_patrol_frame_info(dir / "c/scan.pcd");
  EXPECT_EQ(info.stamp_source, StampSource::mtime);
  EXPECT_GT(info.stamp, 1.7e9);
  EXPECT_TRUE(info.robot.empty());
}

TEST(PatrolInput, ListedInTimeOrderWithBadSidecarsRefused) {
  cbostm::test::TempDir dir;
  dir.write("r2/1765540900.000.pcd", "x");
  dir.write("r1/1765540800.000.pcd", "x");
  dir.write("r1/1765541000.000.pcd", "x");
  dir.write("r3/zz_1765540700.000.pcd", "x");
  dir.write("r3/zz_1765540700.000.truth.yaml", "stamp: [1, 2\n");
  dir.write("r1/notes.txt", "not a frame");
  const auto list = cbostm::list_patrol_frames({dir.path()});
  ASSERT_EQ(list.frames.size(), 3u);
  EXPECT_DOUBLE_EQ(list.frames[0].stamp, 1765540800.0);
  EXPECT_DOUBLE_EQ(list.frames[1].stamp, 1765540900.0);
  EXPECT_DOUBLE_EQ(list.frames[2].stamp, 1765541000.0);
  ASSERT_EQ(list.refused.size(), 1u);
  EXPECT_NE(list.refused[0].second.find("zz_1765540700.000.truth.yaml"), std::string::npos) << list.refused[0].second;
  EXPECT_THROW((void)cbostm::list_patrol_frames({dir / "absent"}), cbostm::Error);
}

}  // namespace
