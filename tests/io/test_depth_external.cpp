// Depth images from real sensors (../shared/data/external): the PCL grabber oracle (depth TIFF vs
// PCL's own organised PCD of the same frame) and the TUM, SUN, NYU and YCB-Video conventions.
#include <cbostm/io/depth_camera.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/match/camera_intrinsics.hpp>

#include "io_test_util.hpp"

#include <algorithm>
#include <cmath>

namespace cbostm::test {
namespace {

#define REQUIRE_EXTERNAL(var)                 \
  const fs::path var = external_data();       \
  if (var.empty()) GTEST_SKIP() << "no external data at " << CBOSTM_EXTERNAL_DATA

struct DepthRange {
  std::size_t finite = 0;
  float min_z = INFINITY, max_z = -INFINITY, median_z = NAN;
};

DepthRange range_of(const Frame& f) {
  DepthRange r;
  std::vector<float> z;
  for (const auto& p : f.points) {
    if (!p.allFinite()) continue;
    z.push_back(p.z());
  }
  r.finite = z.size();
  if (z.empty()) return r;
  std::sort(z.begin(), z.end());
  r.min_z = z.front();
  r.max_z = z.back();
  r.median_z = z[z.size() / 2];
  return r;
}

DepthReading kinect_525(std::uint32_t cx = 320, std::uint32_t cy = 240) {
  DepthReading reading;
  reading.K = {640, 480, 525.0, 525.0, static_cast<double>(cx), static_cast<double>(cy)};
  reading.depth_scale = 0.001;
  return reading;
}

TEST(DepthExternal, GrabberTiffEqualsPclsOrganisedPcd) {
  REQUIRE_EXTERNAL(ext);
  const fs::path dir = ext / "pcl-grabber-oracle";
  int frames = 0;
  for (const char* stamp : {"20121214T142255.814212", "20121214T142256.068683", "20121214T142256.332395"}) {
    const fs::path tiff = dir / "tiff" / (std::string("frame_") + stamp + "_depth.tiff");
    const fs::path pcd = dir / "pcd" / (std::string("frame_") + stamp + ".pcd");
    const Frame got = read_depth_frame(tiff, kinect_525());
    const Frame want = read_frame(pcd);
    ASSERT_EQ(got.width, want.width) << tiff;
    ASSERT_EQ(got.height, want.height) << tiff;
    ASSERT_EQ(got.size(), want.size()) << tiff;
    std::size_t nan_mismatch = 0, finite = 0;
    double worst = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      const bool g = got.points[i].allFinite(), w = want.points[i].allFinite();
      if (g != w) {
        ++nan_mismatch;
        continue;
      }
      if (!g) continue;
      ++finite;
      worst = std::max(worst, static_cast<double>((got.points[i] - want.points[i]).cwiseAbs().maxCoeff()));
    }
    EXPECT_EQ(nan_mismatch, 0u) << tiff;
    EXPECT_GT(finite, 270'000u) << tiff;
    EXPECT_LT(worst, 2e-7) << tiff;
    ++frames;
  }
  EXPECT_EQ(frames, 3);
}

TEST(DepthExternal, GrabberOracleRefusesHalfPixelCentre) {
  // cx = 319.5 (Open3D's PrimeSense default) is off by half a pixel here: 1.6 mm at the edges.
  REQUIRE_EXTERNAL(ext);
  DepthReading r = kinect_525();
  r.K.cx = 319.5;
  const Frame got = read_depth_frame(ext / "pcl-grabber-oracle/tiff/frame_20121214T142255.814212_depth.tiff", r);
  const Frame want = read_frame(ext / "pcl-grabber-oracle/pcd/frame_20121214T142255.814212.pcd");
  double worst = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (got.points[i].allFinite() && want.points[i].allFinite())
      worst = std::max(worst, static_cast<double>((got.points[i] - want.points[i]).cwiseAbs().maxCoeff()));
  }
  EXPECT_GT(worst, 1e-3);
}

TEST(DepthExternal, TumPngIsFiveThousandthsOfAMetre) {
  REQUIRE_EXTERNAL(ext);
  const fs::path dir = ext / "open3d-rgbd-formats/other_formats";
  DepthReading r;
  r.K = read_camera_intrinsics(dir / "camera_primesense.json").K;
  r.convention = DepthConvention::tum;
  const DepthRange tum = range_of(read_depth_frame(dir / "TUM_depth.png", r));
  EXPECT_GT(tum.finite, 200'000u);
  EXPECT_GT(tum.min_z, 0.3f);
  EXPECT_LT(tum.max_z, 10.0f);
  EXPECT_GT(tum.median_z, 0.5f);
  EXPECT_LT(tum.median_z, 5.0f);
  // Read as millimetres instead, the same room would be five times deeper.
  r.convention = DepthConvention::linear;
  const DepthRange mm = range_of(read_depth_frame(dir / "TUM_depth.png", r));
  EXPECT_NEAR(mm.median_z / tum.median_z, 5.0, 1e-3);
}

TEST(DepthExternal, SunPngIsBitRotatedMillimetres) {
  REQUIRE_EXTERNAL(ext);
  const fs::path dir = ext / "open3d-rgbd-formats/other_formats";
  DepthReading r;
  r.K = read_camera_intrinsics(dir / "camera_primesense.json").K;
  r.convention = DepthConvention::sun;
  const DepthRange sun = range_of(read_depth_frame(dir / "SUN_depth.png", r));
  EXPECT_GT(sun.finite, 100'000u);
  EXPECT_GT(sun.min_z, 0.2f);
  EXPECT_LT(sun.max_z, 10.0f);
  EXPECT_GT(sun.median_z, 0.5f);
  EXPECT_LT(sun.median_z, 6.0f);
  // The raw values, read as millimetres, put the room 8 times too far away.
  r.convention = DepthConvention::linear;
  const DepthRange raw = range_of(read_depth_frame(dir / "SUN_depth.png", r));
  EXPECT_GT(raw.median_z, 4 * sun.median_z);
}

TEST(DepthExternal, NyuPgmIsLittleEndianKinectDisparity) {
  REQUIRE_EXTERNAL(ext);
  const fs::path dir = ext / "open3d-rgbd-formats/other_formats";
  const DepthImage image = read_depth_image(dir / "NYU_depth.pgm");
  EXPECT_EQ(image.width, 640u);
  EXPECT_EQ(image.height, 480u);
  EXPECT_TRUE(image.big_endian);
  // The first pixel is 2047, the Kinect's "no return", stored least significant byte first: the
  // NYU files break the Netpbm rule (big-endian), which the nyu convention undoes.
  EXPECT_EQ(image.data[0], 0xff);
  EXPECT_EQ(image.data[1], 0x07);
  DepthReading r;
  r.K = read_camera_intrinsics(dir / "camera_primesense.json").K;
  r.convention = DepthConvention::nyu;
  const DepthRange nyu = range_of(read_depth_frame(dir / "NYU_depth.pgm", r));
  EXPECT_GT(nyu.finite, 200'000u);
  EXPECT_GT(nyu.min_z, 0.3f);
  EXPECT_LT(nyu.max_z, 12.0f);
  EXPECT_GT(nyu.median_z, 0.7f);
  EXPECT_LT(nyu.median_z, 6.0f);
}

TEST(DepthExternal, YcbvPngIsTenthsOfAMillimetre) {
  REQUIRE_EXTERNAL(ext);
  DepthReading r;
  r.K = {640, 480, 1066.778, 1067.487, 312.9869, 241.3109};
  r.depth_scale = 0.0001;  // BOP ycbv depth_scale 0.1 (mm per unit)
  const DepthRange ycb = range_of(read_depth_frame(ext / "ycbv-frame629/depth_000629.png", r));
  // SOURCE.md: non-zero depth 7040 to 36670.
  EXPECT_FLOAT_EQ(ycb.min_z, 0.704f);
  EXPECT_FLOAT_EQ(ycb.max_z, 3.667f);
}

}  // namespace
}  // namespace cbostm::test
