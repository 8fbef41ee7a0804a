// estimate_intrinsics reads the pinhole camera off an organised frame's own points, and refuses
// clouds whose pixels say nothing about where a point lies.
#include <cbostm/core/intrinsics_estimate.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/synth/world.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

namespace {

namespace fs = std::filesystem;

const cbostm::synth::SynthFrame& door_frame() {
  static const cbostm::synth::SynthFrame f = cbostm::synth::render_object_frame({});
  return f;
}

void expect_camera(const cbostm::PinholeIntrinsics& got, double fx, double fy, double cx, double cy,
                   std::uint32_t width, std::uint32_t height) {
  EXPECT_EQ(got.width, width);
  EXPECT_EQ(got.height, height);
  EXPECT_NEAR(got.fx, fx, 0.1);
  EXPECT_NEAR(got.fy, fy, 0.1);
  EXPECT_NEAR(got.cx, cx, 0.1);
  EXPECT_NEAR(got.cy, cy, 0.1);
}

TEST(IntrinsicsEstimate, RecoversTheSimulatedCamera) {
  const cbostm::Frame& frame = door_frame().frame;
  const cbostm::synth::SensorModel sensor;
  const auto K = cbostm::estimate_intrinsics(frame);
  ASSERT_TRUE(K.has_value());
  expect_camera(*K, sensor.fx(), sensor.fy(), sensor.cx(), sensor.cy(), frame.width, frame.height);
}

TEST(IntrinsicsEstimate, RecoversAnOtherCameraOfTheSimulator) {
  cbostm::synth::FrameRequest req;
  req.sensor.width = 320;
  req.sensor.height = 240;
  req.sensor.fov_h_deg = 70.0;
  req.sensor.fov_v_deg = 50.0;
  const cbostm::Frame frame = cbostm::synth::render_object_frame(req).frame;
  const auto K = cbostm::estimate_intrinsics(frame);
  ASSERT_TRUE(K.has_value());
  expect_camera(*K, req.sensor.fx(), req.sensor.fy(), req.sensor.cx(), req.sensor.cy(), 320, 240);
}

// Three real Kinect frames, made by PCL's grabber with fx = fy = 525, cx = 320, cy = 240
// (../shared/data/external/pcl-grabber-oracle/SOURCE.md).
TEST(IntrinsicsEstimate, RecoversTheKinectOfRealFrames) {
  const fs::path dir = fs::path(CBOSTM_EXTERNAL_DATA) / "pcl-grabber-oracle" / "pcd";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no external data at " << dir;
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".pcd") continue;
    const cbostm::Frame frame = cbostm::read_frame(e.path());
    const auto K = cbostm::estimate_intrinsics(frame);
    ASSERT_TRUE(K.has_value()) << e.path();
    expect_camera(*K, 525.0, 525.0, 320.0, 240.0, 640, 480);
    ++frames;
  }
  EXPECT_EQ(frames, 3);
}

// Fewer than 50 points on the coarse grid: the denser one still finds the camera.
TEST(IntrinsicsEstimate, LooksCloserWhenMostOfTheFrameIsEmpty) {
  cbostm::Frame frame = door_frame().frame;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::size_t kept = 0;
  for (std::uint32_t v = 0; v < frame.height; ++v)
    for (std::uint32_t u = 0; u < frame.width; ++u) {
      auto& p = frame.points[v * frame.width + u];
      if (u >= 300 && u < 360 && v >= 200 && v < 260 && p.allFinite()) ++kept;
      else p.setConstant(nan);
    }
  ASSERT_GT(kept, 1000U);
  const cbostm::synth::SensorModel sensor;
  const auto K = cbostm::estimate_intrinsics(frame);
  ASSERT_TRUE(K.has_value());
  expect_camera(*K, sensor.fx(), sensor.fy(), sensor.cx(), sensor.cy(), frame.width, frame.height);
}

TEST(IntrinsicsEstimate, RefusesAnUnorganisedCloud) {
  cbostm::Frame frame = door_frame().frame;
  frame.width = static_cast<std::uint32_t>(frame.points.size());
  frame.height = 1;
  EXPECT_FALSE(cbostm::estimate_intrinsics(frame).has_value());
  // The same points as a list (a crop, a merged map).
  EXPECT_FALSE(cbostm::estimate_intrinsics(cbostm::FrameView(frame.points)).has_value());
}

TEST(IntrinsicsEstimate, RefusesACloudMovedIntoAnotherFrame) {
  const cbostm::Frame& original = door_frame().frame;
  // Registered into the world (z up), as a mapping node republishes it, still 640 x 480.
  cbostm::Frame world = original;
  for (auto& p : world.points) p = (original.W_T_S.cast<float>() * p).eval();
  EXPECT_FALSE(cbostm::estimate_intrinsics(world).has_value());
  // Moved by a small turn and shift of the sensor (another camera's frame on the same robot).
  Eigen::Isometry3f nudge = Eigen::Isometry3f::Identity();
  nudge.rotate(Eigen::AngleAxisf(0.05F, Eigen::Vector3f::UnitY()));
  nudge.translation() = Eigen::Vector3f(0.05F, 0.0F, 0.02F);
  cbostm::Frame moved = original;
  for (auto& p : moved.points) p = (nudge * p).eval();
  EXPECT_FALSE(cbostm::estimate_intrinsics(moved).has_value());
}

TEST(IntrinsicsEstimate, RefusesAFrameWithoutPoints) {
  cbostm::Frame frame = door_frame().frame;
  for (auto& p : frame.points) p.setConstant(std::numeric_limits<float>::quiet_NaN());
  EXPECT_FALSE(cbostm::estimate_intrinsics(frame).has_value());
  // A handful of points is not enough to trust a camera either.
  const cbostm::Frame& full = door_frame().frame;
  for (std::size_t i = 0; i < 40; ++i) frame.points[240 * 640 + 200 + i] = full.points[240 * 640 + 200 + i];
  EXPECT_FALSE(cbostm::estimate_intrinsics(frame).has_value());
}

TEST(IntrinsicsEstimate, RefusesAMirroredImage) {
  // Columns read right to left: u falls as x / z grows, fx would be negative.
  cbostm::Frame frame = door_frame().frame;
  for (std::uint32_t v = 0; v < frame.height; ++v)
    std::reverse(frame.points.begin() + v * frame.width, frame.points.begin() + (v + 1) * frame.width);
  EXPECT_FALSE(cbostm::estimate_intrinsics(frame).has_value());
}

}  // namespace
