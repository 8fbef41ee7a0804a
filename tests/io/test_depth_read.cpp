// Depth images made in code: the back-projection, the PNG round trip, the conventions, and the
// hostile and wrong inputs, each refused with one cbostm::Error naming the file and what is wrong.
#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_camera.hpp>
#include <cbostm/io/depth_image.hpp>

#include "depth_test_files.hpp"
#include "io_test_util.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace cbostm::test {
namespace {

#define EXPECT_HAS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

template <typename Fn>
std::string message_of(Fn fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no cbostm::Error";
  return {};
}

DepthImage ramp_image(std::uint32_t w, std::uint32_t h) {
  DepthImage image;
  image.width = w;
  image.height = h;
  image.row_step = std::size_t{w} * 2;
  image.data.resize(image.row_step * h);
  for (std::uint32_t i = 0; i < w * h; ++i) {
    const auto v = static_cast<std::uint16_t>(i % 7 == 0 ? 0 : 500 + 37 * i);
    std::memcpy(image.data.data() + 2 * i, &v, 2);
  }
  return image;
}

PinholeIntrinsics camera_for(std::uint32_t w, std::uint32_t h) { return {w, h, 100.0, 110.0, w / 2.0, h / 2.0}; }

DepthReading reading_for(std::uint32_t w, std::uint32_t h) {
  DepthReading r;
  r.K = camera_for(w, h);
  return r;
}

TEST(DepthToFrame, BackProjectsThroughThePinhole) {
  const DepthImage image = ramp_image(8, 6);
  const PinholeIntrinsics K = camera_for(8, 6);
  const Frame f = depth_to_frame(image.view(), K, 0.001, "ramp");
  ASSERT_EQ(f.width, 8u);
  ASSERT_EQ(f.height, 6u);
  EXPECT_EQ(f.source, "ramp");
  for (std::uint32_t v = 0; v < 6; ++v) {
    for (std::uint32_t u = 0; u < 8; ++u) {
      const std::uint32_t i = v * 8 + u;
      const Eigen::Vector3f& p = f.points[i];
      if (i % 7 == 0) {
        EXPECT_TRUE(std::isnan(p.x()) && std::isnan(p.y()) && std::isnan(p.z())) << i;
        continue;
      }
      const double z = (500 + 37 * i) * 0.001;
      EXPECT_FLOAT_EQ(p.z(), static_cast<float>(z));
      EXPECT_FLOAT_EQ(p.x(), static_cast<float>((u - K.cx) * z / K.fx));
      EXPECT_FLOAT_EQ(p.y(), static_cast<float>((v - K.cy) * z / K.fy));
    }
  }
}

TEST(DepthToFrame, ReadsBigEndianAndFloatAndPaddedRows) {
  const DepthImage little = ramp_image(5, 4);
  DepthImage big = little;
  big.big_endian = true;
  for (std::size_t i = 0; i + 1 < big.data.size(); i += 2) std::swap(big.data[i], big.data[i + 1]);
  // Floats in metres, rows padded to 32 bytes; NaN and Inf are no return.
  DepthImage metres;
  metres.width = 5;
  metres.height = 4;
  metres.pixel = DepthPixel::f32;
  metres.row_step = 32;
  metres.data.assign(32 * 4, 0);
  for (std::uint32_t v = 0; v < 4; ++v) {
    for (std::uint32_t u = 0; u < 5; ++u) {
      std::uint16_t d = 0;
      std::memcpy(&d, little.data.data() + 2 * (v * 5 + u), 2);
      float m = d == 0 ? (u % 2 ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity())
                       : static_cast<float>(d * 0.001);
      std::memcpy(metres.data.data() + v * 32 + 4 * u, &m, 4);
    }
  }
  const PinholeIntrinsics K = camera_for(5, 4);
  const Frame a = depth_to_frame(little.view(), K, 0.001, "a");
  const Frame b = depth_to_frame(big.view(), K, 0.001, "b");
  const Frame c = depth_to_frame(metres.view(), K, 1.0, "c");
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(same_point(a.points[i], b.points[i])) << i;
    if (a.points[i].allFinite()) {
      EXPECT_LT((a.points[i] - c.points[i]).norm(), 1e-6) << i;
    } else {
      EXPECT_FALSE(c.points[i].allFinite()) << i;
    }
  }
}

TEST(DepthToFrame, RefusesSizeAndIntrinsicsThatDisagree) {
  const DepthImage image = ramp_image(8, 6);
  EXPECT_HAS(message_of([&] { (void)depth_to_frame(image.view(), camera_for(640, 480), 0.001, "d.png"); }),
             "d.png: image is 8x6 but the intrinsics are for 640x480");
  PinholeIntrinsics bad = camera_for(8, 6);
  bad.fx = 0;
  EXPECT_HAS(message_of([&] { (void)depth_to_frame(image.view(), bad, 0.001, "d.png"); }), "d.png: invalid intrinsics");
  bad = camera_for(8, 6);
  bad.cy = std::numeric_limits<double>::quiet_NaN();
  EXPECT_HAS(message_of([&] { (void)depth_to_frame(image.view(), bad, 0.001, "d.png"); }), "invalid intrinsics");
  EXPECT_HAS(message_of([&] { (void)depth_to_frame(image.view(), camera_for(8, 6), -1, "d.png"); }),
             "d.png: depth scale -1");
}

TEST(DepthPng, RoundTripsThroughTheWriter) {
  TempDir dir;
  const DepthImage image = ramp_image(13, 7);
  write_depth_png(dir / "r.png", image.view());
  const DepthImage back = read_depth_image(dir / "r.png");
  ASSERT_EQ(back.width, 13u);
  ASSERT_EQ(back.height, 7u);
  EXPECT_EQ(back.pixel, DepthPixel::u16);
  const Frame a = depth_to_frame(image.view(), camera_for(13, 7), 0.001, "a");
  const Frame b = read_depth_frame(dir / "r.png", reading_for(13, 7));
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_point(a.points[i], b.points[i])) << i;
  EXPECT_EQ(b.source, (dir / "r.png").string());
}

TEST(DepthPng, RefusesTruncatedFiles) {
  TempDir dir;
  write_depth_png(dir / "r.png", ramp_image(64, 48).view());
  const std::string whole = slurp(dir / "r.png");
  for (std::size_t keep : {std::size_t{4}, std::size_t{20}, std::size_t{40}, whole.size() / 2, whole.size() - 5}) {
    spit(dir / "cut.png", whole.substr(0, keep));
    const std::string m = message_of([&] { (void)read_depth_image(dir / "cut.png"); });
    EXPECT_HAS(m, (dir / "cut.png").string() + ": ");
    EXPECT_TRUE(m.find("truncated") != std::string::npos || m.find("signature") != std::string::npos) << m;
  }
}

TEST(DepthPng, RefusesAHugeDeclaredSizeBeforeAllocating) {
  TempDir dir;
  write_depth_png(dir / "r.png", ramp_image(16, 16).view());
  spit(dir / "huge.png", with_ihdr(slurp(dir / "r.png"), 100'000, 100'000, 16, 0));
  const std::string m = message_of([&] { (void)read_depth_image(dir / "huge.png"); });
  EXPECT_HAS(m, "huge.png: image size 100000x100000 is more than the limit of 20000000 points");
  EXPECT_HAS(m, "CBOSTM_READ_MAX_POINTS");
  ReadLimits tight;
  tight.max_points = 100;
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "r.png", tight); }), "limit of 100 points");
}

TEST(DepthPng, RefusesColourAndEightBitImages) {
  TempDir dir;
  write_depth_png(dir / "r.png", ramp_image(16, 16).view());
  const std::string png = slurp(dir / "r.png");
  spit(dir / "rgb.png", with_ihdr(png, 16, 16, 8, 2));
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "rgb.png"); }),
             "rgb.png: 8-bit RGB PNG is not a depth image (expected 16-bit greyscale)");
  spit(dir / "grey8.png", with_ihdr(png, 16, 16, 8, 0));
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "grey8.png"); }), "8-bit grey PNG is not a depth image");
  spit(dir / "notpng.png", "P5\n1 1\n255\nx");
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "notpng.png"); }), "notpng.png: not a PNG file");
}

TEST(DepthPgm, ReadsEightAndSixteenBitWithComments) {
  TempDir dir;
  spit(dir / "a.pgm", tiny_pgm(3, 2, 255, std::string("\x00\x01\x02\x03\x04\xff", 6)));
  const DepthImage a = read_depth_image(dir / "a.pgm");
  ASSERT_EQ(a.width, 3u);
  std::uint16_t v = 0;
  std::memcpy(&v, a.data.data() + 2 * 5, 2);
  EXPECT_EQ(v, 255);
  spit(dir / "b.pgm", tiny_pgm(2, 1, 65535, std::string("\x12\x34\xab\xcd", 4)));
  const DepthImage b = read_depth_image(dir / "b.pgm");
  EXPECT_TRUE(b.big_endian);
  const Frame f = read_depth_frame(dir / "b.pgm", reading_for(2, 1));
  EXPECT_FLOAT_EQ(f.points[0].z(), 0x1234 * 0.001f);
  EXPECT_FLOAT_EQ(f.points[1].z(), 0xabcd * 0.001f);
}

TEST(DepthPgm, RefusesBadHeadersAndShortData) {
  TempDir dir;
  spit(dir / "zero.pgm", tiny_pgm(2, 2, 0, "abcd"));
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "zero.pgm"); }),
             "zero.pgm: PGM header: maxval 0 is out of range (1 to 65535)");
  spit(dir / "big.pgm", tiny_pgm(2, 2, 70000, "abcdabcd"));
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "big.pgm"); }), "maxval 70000 is out of range");
  spit(dir / "short.pgm", tiny_pgm(4, 4, 65535, std::string(10, '\x01')));
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "short.pgm"); }),
             "short.pgm: truncated: 10 bytes of pixels, expected 32");
  spit(dir / "above.pgm", tiny_pgm(2, 1, 1000, std::string("\x03\xe9\x00\x01", 4)));
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "above.pgm"); }), "1 samples are above the header's maxval 1000");
  spit(dir / "ascii.pgm", "P2\n1 1\n255\n7\n");
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "ascii.pgm"); }), "plain (ascii, P2) PGM is not supported");
  spit(dir / "noheight.pgm", "P5\n12 # width only\n");
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "noheight.pgm"); }),
             "noheight.pgm: PGM header: height is missing");
  spit(dir / "huge.pgm", "P5 4000000000 4000000000 65535\n");
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "huge.pgm"); }), "limit of 20000000 points");
}

TEST(DepthTiff, ReadsSixteenBitAndFloat) {
  TempDir dir;
  spit(dir / "u16.tif", tiny_tiff(3, 2, 16, 1, u16_bytes({0, 1000, 2000, 3000, 4000, 5000})));
  const Frame f = read_depth_frame(dir / "u16.tif", reading_for(3, 2));
  EXPECT_FALSE(f.points[0].allFinite());
  EXPECT_FLOAT_EQ(f.points[5].z(), 5.0f);
  const float metres[2] = {1.25f, 0.0f};
  spit(dir / "f32.tiff", tiny_tiff(2, 1, 32, 3, std::string(reinterpret_cast<const char*>(metres), 8)));
  const Frame g = read_depth_frame(dir / "f32.tiff", reading_for(2, 1));  // float: metres by default
  EXPECT_FLOAT_EQ(g.points[0].z(), 1.25f);
  EXPECT_FALSE(g.points[1].allFinite());
}

TEST(DepthTiff, RefusesOtherSampleTypesAndBrokenFilesQuietly) {
  TempDir dir;
  spit(dir / "u8.tif", tiny_tiff(2, 2, 8, 1, "abcd"));
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "u8.tif"); }),
             "u8.tif: 8-bit unsigned TIFF is not a depth image (expected 16-bit unsigned or 32-bit float)");
  spit(dir / "rgb.tif", tiny_tiff(2, 1, 16, 1, std::string(12, '\0'), 3));
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "rgb.tif"); }), "rgb.tif: TIFF with 3 samples per pixel");
  spit(dir / "s16.tif", tiny_tiff(2, 1, 16, 2, std::string(4, '\0')));
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "s16.tif"); }), "16-bit signed TIFF is not a depth image");
  const std::string good = tiny_tiff(8, 8, 16, 1, std::string(128, '\x01'));
  spit(dir / "cut.tif", good.substr(0, good.size() - 50));
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "cut.tif"); }), "cut.tif: bad TIFF: row");
  spit(dir / "junk.tif", "II*\0garbage garbage garbage");
  testing::internal::CaptureStderr();
  EXPECT_HAS(message_of([&] { (void)read_depth_image(dir / "junk.tif"); }), "junk.tif: bad TIFF: ");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");  // libtiff prints nothing of its own
}

TEST(DepthFrame, SizeMustAgreeWithTheIntrinsics) {
  TempDir dir;
  write_depth_png(dir / "r.png", ramp_image(16, 12).view());
  EXPECT_HAS(message_of([&] { (void)read_depth_frame(dir / "r.png", reading_for(640, 480)); }),
             "r.png: image is 16x12 but the intrinsics are for 640x480");
}

TEST(DepthFrame, ReadFrameSaysADepthImageNeedsIntrinsics) {
  TempDir dir;
  write_depth_png(dir / "r.png", ramp_image(4, 4).view());
  EXPECT_HAS(message_of([&] { (void)read_frame(dir / "r.png"); }), "r.png: a depth image needs pinhole intrinsics");
}

TEST(DepthConventions, SunRotatesBackAndNyuIsDisparity) {
  DepthImage sun = ramp_image(1, 1);
  const std::uint16_t mm = 1234;
  const auto stored = static_cast<std::uint16_t>((mm << 3) | (mm >> 13));
  std::memcpy(sun.data.data(), &stored, 2);
  const DepthImage back = apply_depth_convention(sun, DepthConvention::sun);
  std::uint16_t v = 0;
  std::memcpy(&v, back.data.data(), 2);
  EXPECT_EQ(v, mm);
  DepthImage nyu = ramp_image(2, 1);
  const std::uint16_t disparities[2] = {800, 2047};
  std::memcpy(nyu.data.data(), disparities, 4);
  nyu.big_endian = true;  // as read_depth_image says of a PGM, while NYU's bytes are little-endian
  const DepthImage metres = apply_depth_convention(nyu, DepthConvention::nyu);
  float m[2] = {};
  std::memcpy(m, metres.data.data(), 8);
  EXPECT_FLOAT_EQ(m[0], static_cast<float>(351.3 / (1092.5 - 800)));
  EXPECT_EQ(m[1], 0.0f);  // 2047: no return
  EXPECT_EQ(parse_depth_convention("tum"), DepthConvention::tum);
  EXPECT_HAS(message_of([] { (void)parse_depth_convention("kinect"); }), "unknown depth convention 'kinect'");
}

}  // namespace
}  // namespace cbostm::test

namespace cbostm::test {
namespace {

// The fuzz seeds are valid images, so that the fuzzers start from inputs that reach the pixels.
TEST(DepthFuzzSeeds, EverySeedReads) {
  std::size_t read = 0;
  for (const char* format : {"png", "tiff", "pgm"}) {
    for (const auto& e : fs::directory_iterator(fs::path(CBOSTM_SOURCE_DIR) / "tests/fuzz/corpus" / format)) {
      EXPECT_NO_THROW((void)read_depth_image(e.path())) << e.path();
      ++read;
    }
  }
  EXPECT_GE(read, 9u);
}

}  // namespace
}  // namespace cbostm::test
