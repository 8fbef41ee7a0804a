// Intrinsics files: ROS camera_info, a CameraInfo message, Open3D and BOP JSON; and the mistakes
// a user makes in them, each named with file, line and key.
#include <cbostm/core/error.hpp>
#include <cbostm/match/camera_intrinsics.hpp>

#include "io_test_util.hpp"

namespace cbostm::test {
namespace {

#define EXPECT_HAS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

std::string refusal(const fs::path& p) {
  try {
    (void)read_camera_intrinsics(p);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << p << " was read";
  return {};
}

const char* kCameraInfo = R"(image_width: 640
image_height: 480
camera_name: depth
camera_matrix:
  rows: 3
  cols: 3
  data: [570.3, 0, 319.5, 0, 571.1, 239.5, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.01, -0.02, 0, 0, 0]
)";

TEST(CameraIntrinsics, ReadsRosCameraInfo) {
  TempDir dir;
  spit(dir / "camera_info.yaml", kCameraInfo);
  const DepthCamera c = read_camera_intrinsics(dir / "camera_info.yaml");
  EXPECT_EQ(c.K.width, 640u);
  EXPECT_EQ(c.K.height, 480u);
  EXPECT_DOUBLE_EQ(c.K.fx, 570.3);
  EXPECT_DOUBLE_EQ(c.K.fy, 571.1);
  EXPECT_DOUBLE_EQ(c.K.cx, 319.5);
  EXPECT_DOUBLE_EQ(c.K.cy, 239.5);
  EXPECT_FALSE(c.depth_scale);
}

TEST(CameraIntrinsics, ReadsACameraInfoMessage) {
  TempDir dir;
  spit(dir / "msg.yml", "height: 4\nwidth: 6\ndistortion_model: plumb_bob\nD: []\nK: [5, 0, 3, 0, 6, 2, 0, 0, 1]\n");
  const DepthCamera c = read_camera_intrinsics(dir / "msg.yml");
  EXPECT_EQ(c.K.width, 6u);
  EXPECT_DOUBLE_EQ(c.K.fy, 6);
  EXPECT_DOUBLE_EQ(c.K.cy, 2);
}

TEST(CameraIntrinsics, ReadsOpen3dColumnMajorJson) {
  TempDir dir;
  // Tabs, as Open3D writes them.
  spit(dir / "o3d.json",
       "{\n\t\"width\" : 640,\n\t\"height\" : 480,\n\t\"intrinsic_matrix\" :\n\t[\n\t\t525.0,\n\t\t0,\n\t\t0,\n\t\t0,\n"
       "\t\t526.0,\n\t\t0,\n\t\t319.5,\n\t\t239.5,\n\t\t1\n\t]\n}\n");
  const DepthCamera c = read_camera_intrinsics(dir / "o3d.json");
  EXPECT_DOUBLE_EQ(c.K.fx, 525.0);
  EXPECT_DOUBLE_EQ(c.K.fy, 526.0);
  EXPECT_DOUBLE_EQ(c.K.cx, 319.5);
  EXPECT_DOUBLE_EQ(c.K.cy, 239.5);
}

TEST(CameraIntrinsics, ReadsTheRealPrimesenseJson) {
  const fs::path ext = external_data();
  if (ext.empty()) GTEST_SKIP() << "no external data";
  const DepthCamera c = read_camera_intrinsics(ext / "open3d-rgbd-formats/other_formats/camera_primesense.json");
  EXPECT_EQ(c.K.width, 640u);
  EXPECT_DOUBLE_EQ(c.K.fx, 525.0);
  EXPECT_DOUBLE_EQ(c.K.cx, 319.5);
  EXPECT_DOUBLE_EQ(c.K.cy, 239.5);
}

TEST(CameraIntrinsics, ReadsBopJsonWithItsDepthScale) {
  TempDir dir;
  spit(dir / "camera.json", R"({"cx": 312.9869, "cy": 241.3109, "depth_scale": 0.1, "fx": 1066.778, "fy": 1067.487,
  "height": 480, "width": 640})");
  const DepthCamera c = read_camera_intrinsics(dir / "camera.json");
  EXPECT_DOUBLE_EQ(c.K.fx, 1066.778);
  EXPECT_DOUBLE_EQ(c.K.cy, 241.3109);
  ASSERT_TRUE(c.depth_scale);
  EXPECT_DOUBLE_EQ(*c.depth_scale, 0.0001);
}

TEST(CameraIntrinsics, NamesFileLineAndKeyOfEachMistake) {
  TempDir dir;
  std::string missing = kCameraInfo;
  missing.replace(missing.find("image_height: 480\n"), 18, "");
  spit(dir / "missing.yaml", missing);
  EXPECT_HAS(refusal(dir / "missing.yaml"), "missing.yaml:1: image_height: missing (required)");
  std::string eight = kCameraInfo;
  eight.replace(eight.find(", 0, 0, 1]"), 10, ", 0, 1]");
  spit(dir / "eight.yaml", eight);
  EXPECT_HAS(refusal(dir / "eight.yaml"), "eight.yaml:7: camera_matrix.data: expected 9 numbers (a 3x3 matrix), found 8");
  std::string skew = kCameraInfo;
  skew.replace(skew.find("570.3, 0,"), 9, "570.3, 2,");
  spit(dir / "skew.yaml", skew);
  EXPECT_HAS(refusal(dir / "skew.yaml"), "camera_matrix.data: expected a pinhole camera matrix");
  std::string rows = kCameraInfo;
  rows.replace(rows.find("rows: 3"), 7, "rows: 2");
  spit(dir / "rows.yaml", rows);
  EXPECT_HAS(refusal(dir / "rows.yaml"), "camera_matrix: expected rows: 3 and cols: 3");
  spit(dir / "word.yaml", std::string(kCameraInfo).replace(0, 16, "image_width: wide"));
  EXPECT_HAS(refusal(dir / "word.yaml"), "word.yaml:1: image_width: expected a whole number, found 'wide'");
  spit(dir / "none.json", R"({"width": 640, "height": 480})");
  EXPECT_HAS(refusal(dir / "none.json"), "none.json:1: intrinsics: no camera matrix found");
  spit(dir / "broken.json", "{\"fx\": 5, ");
  EXPECT_HAS(refusal(dir / "broken.json"), "broken.json:");
  spit(dir / "zero.json", R"({"fx": 0, "fy": 1, "cx": 1, "cy": 1, "width": 2, "height": 2})");
  EXPECT_HAS(refusal(dir / "zero.json"), "zero.json:1: fx: 0 must be > 0");
  EXPECT_HAS(refusal(dir / "absent.yaml"), "absent.yaml: no such file");
}

}  // namespace
}  // namespace cbostm::test
