// BagReader on bags written here with rosbag_storage's own writer: every PointCloud2 layout and
// depth Image encoding it reads comes back point for point with its TF, and every bad input is one
// clear message naming the bag and what is wrong.
#include <cbostm/bag/bag_frames.hpp>
#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_image.hpp>

#include "bag_test_util.hpp"
#include "bag_writer.hpp"
#include "error_of.hpp"
#include "temp_dir.hpp"
#include "test_frames.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

namespace cbostm::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A small organised frame with NaN holes: 64 x 48 of boxes.
Frame small_frame() {
  Camera cam;
  cam.width = 64;
  cam.height = 48;
  cam.fx = cam.fy = 55.4;
  const std::vector<Box> boxes = {{{3.0, -3.0, 0.0}, {3.1, 3.0, 3.0}}, {{2.0, -0.2, 0.4}, {2.3, 0.2, 1.2}}};
  return render_boxes(boxes, look_at({0.5, 0.0, 1.0}, {3.0, 0.0, 0.8}), cam, 7);
}

// W_T_R of the robot base and R_T_S of the camera on it.
const Eigen::Isometry3d kBase = Eigen::Translation3d(1.0, 2.0, 0.0) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
const Eigen::Isometry3d kMount = Eigen::Translation3d(0.15, 0.0, 1.05) *
                                 Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX());

void write_tf(BagWriter& bag, std::uint32_t sec) {
  bag.transform("map", "base_link", kBase, stamp(sec, 0), false);
  bag.transform("base_link", "camera_depth_optical_frame", kMount, stamp(sec, 0), true);
}

void expect_same_points(const Frame& got, const Frame& want) {
  ASSERT_EQ(got.points.size(), want.points.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < got.points.size(); ++i) {
    const bool nan_got = !got.points[i].allFinite(), nan_want = !want.points[i].allFinite();
    if (nan_got != nan_want || (!nan_got && got.points[i] != want.points[i])) ++differ;
  }
  EXPECT_EQ(differ, 0U);
}

void expect_near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_TRUE(a.isApprox(b, 1e-9)) << a.matrix() << "\n vs\n" << b.matrix();
}

bag::CameraInfoMessage camera_info_of(const PinholeIntrinsics& K) {
  bag::CameraInfoMessage info;
  info.width = K.width;
  info.height = K.height;
  const double k[9] = {K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1};
  std::copy(k, k + 9, info.K);
  return info;
}

// Every message of the topic, frames and refusals alike.
std::vector<BagMessage> messages_of(const fs::path& path, const BagReadOptions& options) {
  std::vector<BagMessage> got;
  BagReader(path).read(options, [&](BagMessage&& m) {
    got.push_back(std::move(m));
    return true;
  });
  return got;
}

class BagRead : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!bag_support_built()) GTEST_SKIP() << "built without rosbag support (CBOSTM_WITH_ROS=OFF)";
  }
  TempDir dir;
};

// tf2 interpolates between TF samples but never extrapolates: a cloud stamped after the robot's
// last pose has no pose.
TEST_F(BagRead, ACloudAfterTheLastTfSampleHasNoPose) {
  const fs::path path = dir / "late.bag";
  {
    BagWriter bag(path.string());
    write_tf(bag, 100);
    bag.cloud("/camera/depth/points", cloud_message(small_frame(), stamp(100, 500, "camera_depth_optical_frame")));
  }
  BagReadOptions options;
  options.topic = "/camera/depth/points";
  const std::vector<BagMessage> got = messages_of(path, options);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].name, path.string() + ":/camera/depth/points@100.000000500");
  EXPECT_FALSE(got[0].frame);
  EXPECT_THAT(got[0].refusal, HasSubstr("no transform"));
}

TEST_F(BagRead, PointCloud2ValuesShapeAndPose) {
  const Frame frame = small_frame();
  const fs::path path = dir / "exact.bag";
  const std::vector<CloudLayout> layouts = {{}, {true, false, false, false}, {false, true, false, false},
                                            {true, true, true, false}, {false, true, false, true},
                                            {true, false, true, true}};
  {
    BagWriter bag(path.string());
    for (std::uint32_t i = 0; i < layouts.size(); ++i) {
      write_tf(bag, 200 + i);
      bag.cloud("/camera/depth/points", cloud_message(frame, stamp(200 + i, 0, "/camera_depth_optical_frame"), layouts[i]));
    }
  }
  BagReadOptions options;
  options.topic = "/camera/depth/points";
  const std::vector<Frame> frames = BagReader(path).read_frames(options);
  ASSERT_EQ(frames.size(), layouts.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(frames[i].width, frame.width);
    EXPECT_EQ(frames[i].height, frame.height);
    expect_same_points(frames[i], frame);
    expect_near(frames[i].W_T_S, kBase * kMount);
    ASSERT_TRUE(frames[i].stamp);
    EXPECT_DOUBLE_EQ(*frames[i].stamp, 200.0 + i);
    EXPECT_EQ(frames[i].source, path.string() + ":/camera/depth/points@" + std::to_string(200 + i) + ".000000000");
  }
  // In the base frame instead of the map, and in the sensor's own frame.
  options.world_frame = "base_link";
  expect_near(BagReader(path).read_frames(options)[0].W_T_S, kMount);
  options.world_frame = "camera_depth_optical_frame";
  expect_near(BagReader(path).read_frames(options)[0].W_T_S, Eigen::Isometry3d::Identity());
}

TEST_F(BagRead, DepthImagesWithTheirCameraInfo) {
  const PinholeIntrinsics K{8, 6, 5.0, 5.5, 3.5, 2.5};
  std::vector<std::uint16_t> mm(8 * 6);
  for (std::size_t i = 0; i < mm.size(); ++i) mm[i] = static_cast<std::uint16_t>(i % 7 == 0 ? 0 : 1000 + 10 * i);
  std::vector<float> metres(mm.size());
  for (std::size_t i = 0; i < mm.size(); ++i) metres[i] = mm[i] == 0 ? NAN : mm[i] * 0.001f;

  bag::ImageMessage u16;
  u16.header = stamp(300, 0, "camera_depth_optical_frame");
  u16.width = 8;
  u16.height = 6;
  u16.encoding = "16UC1";
  u16.step = 20;  // 4 bytes of row padding
  u16.data.assign(std::size_t{u16.step} * u16.height, 0xee);
  for (std::uint32_t r = 0; r < 6; ++r) std::memcpy(u16.data.data() + r * u16.step, mm.data() + r * 8, 16);
  bag::ImageMessage f32 = u16;
  f32.header = stamp(301, 0, "camera_depth_optical_frame");
  f32.encoding = "32FC1";
  f32.step = 32;
  f32.data.resize(std::size_t{f32.step} * f32.height);
  std::memcpy(f32.data.data(), metres.data(), f32.data.size());
  bag::CameraInfoMessage info = camera_info_of(K);

  const fs::path path = dir / "depth.bag";
  {
    BagWriter bag(path.string());
    for (const auto* image : {&u16, &f32}) {
      write_tf(bag, image->header.sec);
      info.header = image->header;
      bag.camera_info("/camera/depth/camera_info", info);
      bag.image("/camera/depth/image_raw", *image);
    }
  }
  BagReadOptions options;
  options.topic = "/camera/depth/image_raw";
  const std::vector<Frame> frames = BagReader(path).read_frames(options);
  ASSERT_EQ(frames.size(), 2U);
  const DepthImageView want_u16{reinterpret_cast<const std::uint8_t*>(mm.data()), 8, 6, 16, DepthPixel::u16, false};
  const DepthImageView want_f32{reinterpret_cast<const std::uint8_t*>(metres.data()), 8, 6, 32, DepthPixel::f32, false};
  expect_same_points(frames[0], depth_to_frame(want_u16, K, 0.001, "want"));
  expect_same_points(frames[1], depth_to_frame(want_f32, K, 1.0, "want"));
  for (const Frame& f : frames) {
    EXPECT_EQ(f.width, 8U);
    EXPECT_EQ(f.height, 6U);
    expect_near(f.W_T_S, kBase * kMount);
  }
}

// compressed_depth_image_transport's messages: a 12-byte header (format, depth quantisation A, B)
// and a 16-bit PNG of millimetres (16UC1) or of quantised inverse depth (32FC1: z = A / (v - B)).
TEST_F(BagRead, CompressedDepthPng) {
  std::vector<std::uint16_t> mm(8 * 6);
  for (std::size_t i = 0; i < mm.size(); ++i) mm[i] = static_cast<std::uint16_t>(i % 7 == 0 ? 0 : 900 + 13 * i);
  const fs::path png = dir / "d.png";
  write_depth_png(png, {reinterpret_cast<const std::uint8_t*>(mm.data()), 8, 6, 16, DepthPixel::u16, false});
  std::ifstream in(png, std::ios::binary);
  const std::vector<std::uint8_t> png_bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const float A = 2000.0f, B = -50.0f;
  std::vector<std::uint8_t> config(12, 0);
  std::memcpy(config.data() + 4, &A, 4);
  std::memcpy(config.data() + 8, &B, 4);

  bag::CompressedImageMessage u16{stamp(400, 0, "camera_depth_optical_frame"), "16UC1; compressedDepth png", config};
  u16.data.insert(u16.data.end(), png_bytes.begin(), png_bytes.end());
  bag::CompressedImageMessage f32 = u16;
  f32.header = stamp(401, 0, "camera_depth_optical_frame");
  f32.format = "32FC1; compressedDepth png";
  bag::CompressedImageMessage jpeg = u16;
  jpeg.header = stamp(402, 0, "camera_depth_optical_frame");
  jpeg.format = "16UC1; compressedDepth rvl";
  const PinholeIntrinsics K{8, 6, 5.0, 5.5, 3.5, 2.5};
  bag::CameraInfoMessage info = camera_info_of(K);
  const fs::path path = dir / "compressed.bag";
  {
    BagWriter bag(path.string());
    for (const auto* image : {&u16, &f32, &jpeg}) {
      write_tf(bag, image->header.sec);
      info.header = image->header;
      bag.camera_info("/camera/depth/camera_info", info);
      bag.compressed_image("/camera/depth/image_raw/compressedDepth", *image);
    }
  }
  BagReadOptions options;
  options.topic = "/camera/depth/image_raw/compressedDepth";
  const std::vector<BagMessage> got = messages_of(path, options);
  ASSERT_EQ(got.size(), 3U);
  ASSERT_TRUE(got[0].frame) << got[0].refusal;
  ASSERT_TRUE(got[1].frame) << got[1].refusal;
  std::vector<float> metres(mm.size());
  for (std::size_t i = 0; i < mm.size(); ++i) metres[i] = mm[i] == 0 ? NAN : A / (static_cast<float>(mm[i]) - B);
  expect_same_points(*got[0].frame,
                     depth_to_frame({reinterpret_cast<const std::uint8_t*>(mm.data()), 8, 6, 16, DepthPixel::u16, false},
                                    K, 0.001, "want"));
  expect_same_points(*got[1].frame, depth_to_frame({reinterpret_cast<const std::uint8_t*>(metres.data()), 8, 6, 32,
                                                    DepthPixel::f32, false},
                                                   K, 1.0, "want"));
  expect_near(got[0].frame->W_T_S, kBase * kMount);
  EXPECT_EQ(got[2].refusal, path.string() + ":/camera/depth/image_raw/compressedDepth@402.000000000: CompressedImage "
                                            "format '16UC1; compressedDepth rvl' is not read (expected \"16UC1; "
                                            "compressedDepth png\" or \"32FC1; compressedDepth png\")");
}

// --- bad input: one message each, naming the bag and what is wrong ---

TEST_F(BagRead, NoSuchTopicListsTheTopicsThere) {
  const fs::path path = dir / "topics.bag";
  {
    BagWriter bag(path.string());
    write_tf(bag, 10);
    bag.cloud("/camera/depth/points", cloud_message(small_frame(), stamp(10, 0, "camera_depth_optical_frame")));
  }
  BagReadOptions options;
  options.topic = "/camera/depth_registered/points";
  const std::string e = error_of([&] { (void)BagReader(path).read_frames(options); });
  EXPECT_THAT(e, HasSubstr(path.string() + ": no topic '/camera/depth_registered/points' in this bag"));
  EXPECT_THAT(e, HasSubstr("/camera/depth/points (sensor_msgs/PointCloud2, 1 messages)"));
  EXPECT_THAT(e, HasSubstr("/tf (tf2_msgs/TFMessage, 1 messages)"));
}

TEST_F(BagRead, ATopicOfAnotherTypeIsNamedWithItsType) {
  const fs::path path = dir / "text.bag";
  {
    BagWriter bag(path.string());
    bag.text("/chatter", "hello", stamp(5, 0));
  }
  BagReadOptions options;
  options.topic = "/chatter";
  EXPECT_THAT(error_of([&] { (void)BagReader(path).read_frames(options); }),
              HasSubstr(path.string() + ": topic /chatter is std_msgs/String; frames are read from"));
}

TEST_F(BagRead, TruncatedMissingAndNotABag) {
  const fs::path path = dir / "whole.bag";
  {
    BagWriter bag(path.string());
    write_tf(bag, 10);
    bag.cloud("/camera/depth/points", cloud_message(small_frame(), stamp(10, 0, "camera_depth_optical_frame")));
  }
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::size_t keep : {bytes.size() - 100, bytes.size() / 2, std::size_t{4200}, std::size_t{20}}) {
    SCOPED_TRACE(keep);
    const fs::path cut = dir / ("cut" + std::to_string(keep) + ".bag");
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, keep);
    BagReadOptions options;
    options.topic = "/camera/depth/points";
    EXPECT_THAT(error_of([&] { (void)BagReader(cut).read_frames(options); }),
                HasSubstr(cut.string() + ": not a readable ROS bag: "));
  }
  // A header field claiming more bytes than its header holds (rosbag_storage would read past its
  // buffer): the first field of the bag header record, after the version line and the header length.
  std::string lying = bytes;
  const std::uint32_t huge = 100000;
  std::memcpy(lying.data() + 13 + 4, &huge, 4);
  const fs::path corrupt = dir / "corrupt.bag";
  std::ofstream(corrupt, std::ios::binary) << lying;
  EXPECT_THAT(error_of([&] { (void)BagReader(corrupt); }),
              HasSubstr(corrupt.string() + ": not a readable ROS bag: a header field at byte 17 claims 100000 bytes"));
  const fs::path text = dir / "notes.bag";
  std::ofstream(text) << "not a bag\n";
  EXPECT_THAT(error_of([&] { (void)BagReader(text); }), HasSubstr(text.string() + ": not a readable ROS bag: "));
  EXPECT_EQ(error_of([&] { (void)BagReader(dir / "none.bag"); }), (dir / "none.bag").string() + ": no such file");
}

TEST_F(BagRead, MissingTfIsARefusalNamingFramesAndStamp) {
  const fs::path path = dir / "notf.bag";
  {
    BagWriter bag(path.string());
    bag.transform("base_link", "camera_depth_optical_frame", kMount, stamp(10, 0), true);  // but no map -> base_link
    bag.cloud("/camera/depth/points", cloud_message(small_frame(), stamp(10, 250, "camera_depth_optical_frame")));
  }
  BagReadOptions options;
  options.topic = "/camera/depth/points";
  const std::vector<BagMessage> got = messages_of(path, options);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_FALSE(got[0].frame);
  EXPECT_THAT(got[0].refusal, HasSubstr(path.string() + ":/camera/depth/points@10.000000250: no transform from "
                                                        "'camera_depth_optical_frame' to the world frame 'map'"));
  EXPECT_THAT(got[0].refusal, HasSubstr("at 10.000000250"));
  EXPECT_EQ(error_of([&] { (void)BagReader(path).read_frames(options); }), got[0].refusal);
}

TEST_F(BagRead, UnsupportedEncodingAndCameraInfoOfAnotherSize) {
  const bag::ImageMessage rgb = small_image(stamp(20, 0, "camera_rgb_optical_frame"), "rgb8");
  const bag::ImageMessage depth = small_image(stamp(21, 0, "camera_depth_optical_frame"), "16UC1");
  bag::CameraInfoMessage info = vga_camera_info(rgb.header);
  const fs::path path = dir / "images.bag";
  {
    BagWriter bag(path.string());
    write_tf(bag, 20);
    write_tf(bag, 21);
    info.header = rgb.header;
    bag.camera_info("/camera/rgb/camera_info", info);
    bag.image("/camera/rgb/image_raw", rgb);
    info.header = depth.header;
    bag.camera_info("/camera/depth/camera_info", info);
    bag.image("/camera/depth/image_raw", depth);
  }
  BagReadOptions options;
  options.topic = "/camera/rgb/image_raw";
  EXPECT_EQ(error_of([&] { (void)BagReader(path).read_frames(options); }),
            path.string() + ":/camera/rgb/image_raw@20.000000000: Image encoding 'rgb8' is not a depth encoding "
                            "(16UC1 or mono16 in mm, 32FC1 in m)");
  options.topic = "/camera/depth/image_raw";
  EXPECT_EQ(error_of([&] { (void)BagReader(path).read_frames(options); }),
            path.string() + ":/camera/depth/image_raw@21.000000000: the image is 4 x 3 but its CameraInfo on "
                            "/camera/depth/camera_info says 640 x 480");
  options.camera_info_topic = "/camera/none/camera_info";
  EXPECT_THAT(error_of([&] { (void)BagReader(path).read_frames(options); }),
              HasSubstr(path.string() + ": no sensor_msgs/CameraInfo on /camera/none/camera_info"));
}

TEST_F(BagRead, ACloudWhoseLayoutDoesNotAddUp) {
  bag::CloudMessage short_data = cloud_message(small_frame(), stamp(30, 0, "camera_depth_optical_frame"));
  short_data.data.resize(short_data.data.size() - 1);
  bag::CloudMessage no_z = cloud_message(small_frame(), stamp(31, 0, "camera_depth_optical_frame"));
  no_z.fields.pop_back();
  bag::CloudMessage int_x = cloud_message(small_frame(), stamp(32, 0, "camera_depth_optical_frame"));
  int_x.fields[0].datatype = bag::int32;
  const fs::path path = dir / "layout.bag";
  {
    BagWriter bag(path.string());
    for (std::uint32_t s = 30; s < 33; ++s) write_tf(bag, s);
    bag.cloud("/a", short_data);
    bag.cloud("/b", no_z);
    bag.cloud("/c", int_x);
  }
  const BagReader reader(path);
  BagReadOptions options;
  options.topic = "/a";
  EXPECT_THAT(error_of([&] { (void)reader.read_frames(options); }),
              HasSubstr(path.string() + ":/a@30.000000000: PointCloud2 data has 36863 bytes; 48 x 64 rows"));
  options.topic = "/b";
  EXPECT_EQ(error_of([&] { (void)reader.read_frames(options); }),
            path.string() + ":/b@31.000000000: PointCloud2 has no field 'z' (fields: 'x', 'y')");
  options.topic = "/c";
  EXPECT_THAT(error_of([&] { (void)reader.read_frames(options); }),
              HasSubstr("PointCloud2 field 'x' has datatype 5; x, y and z must be FLOAT32 (7) or FLOAT64 (8)"));
}

}  // namespace
}  // namespace cbostm::test
