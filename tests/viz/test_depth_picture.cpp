// Depth pictures: one fixed colour per depth whatever else the frame holds, "no return" in a colour
// no depth gets, a key under the image, PNG and SVG from the same drawing.
#include <cbostm/core/error.hpp>
#include <cbostm/viz/depth_picture.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

using cbostm::viz::Rgb;

struct Decoded {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  [[nodiscard]] Rgb at(int x, int y) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

Decoded decode(const std::string& png) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_NE(png_image_begin_read_from_memory(&image, png.data(), png.size()), 0) << image.message;
  image.format = PNG_FORMAT_RGB;
  Decoded d;
  d.width = static_cast<int>(image.width);
  d.height = static_cast<int>(image.height);
  d.rgb.resize(PNG_IMAGE_SIZE(image));
  EXPECT_NE(png_image_finish_read(&image, nullptr, d.rgb.data(), 0, nullptr), 0) << image.message;
  return d;
}

// An organised frame whose left half is a wall at `left_z` and right half at `right_z`.
cbostm::Frame two_walls(std::uint32_t w, std::uint32_t h, float left_z, float right_z) {
  cbostm::Frame f;
  f.width = w;
  f.height = h;
  f.source = "two_walls";
  for (std::uint32_t v = 0; v < h; ++v)
    for (std::uint32_t u = 0; u < w; ++u) f.points.emplace_back(0.f, 0.f, u < w / 2 ? left_z : right_z);
  return f;
}

int distance(Rgb a, Rgb b) {
  int d = 0;
  for (int i = 0; i < 3; ++i) d += std::abs(int{a[static_cast<std::size_t>(i)]} - int{b[static_cast<std::size_t>(i)]});
  return d;
}

TEST(DepthColour, NoReturnIsAColourNoDepthGets) {
  const cbostm::viz::DepthColourScale scale;
  EXPECT_EQ(cbostm::viz::depth_colour(std::numeric_limits<float>::quiet_NaN(), scale), cbostm::viz::kNoReturnColour);
  int nearest = 1 << 20;
  for (int i = 0; i <= 1000; ++i) nearest = std::min(nearest, distance(cbostm::viz::turbo(i / 1000.0), cbostm::viz::kNoReturnColour));
  // Summed over R, G, B: far from grey at every depth, and the near end is not near black either.
  EXPECT_GE(nearest, 90);
  EXPECT_GE(distance(cbostm::viz::turbo(0.0), cbostm::viz::kNoReturnColour), 200);
  EXPECT_THROW((cbostm::viz::DepthColourScale{3.0, 2.0}.validate()), cbostm::Error);
}

TEST(DepthPicture, TheSameDepthHasTheSameColourInEveryPicture) {
  // A wall at 2 m beside a near one, then beside a far one: stretched scales would colour it
  // differently; the fixed scale colours it the same.
  const std::string a = cbostm::viz::depth_picture(two_walls(400, 100, 2.0f, 0.8f));
  const std::string b = cbostm::viz::depth_picture(two_walls(400, 100, 2.0f, 7.5f));
  const Decoded da = decode(a), db = decode(b);
  ASSERT_EQ(da.width, 400);
  EXPECT_EQ(da.height, 100 + 40);  // the image, then its key
  EXPECT_EQ(da.at(50, 50), db.at(50, 50));
  EXPECT_EQ(da.at(50, 50), cbostm::viz::depth_colour(2.0f, {}));
  EXPECT_NE(da.at(350, 50), db.at(350, 50));
}

TEST(DepthPicture, NoReturnPixelsAreGreyAndTheKeyShowsTheScale) {
  cbostm::Frame f = two_walls(320, 60, 1.0f, 1.0f);
  for (std::size_t i = 0; i < f.points.size(); i += 2) f.points[i].z() = std::numeric_limits<float>::quiet_NaN();
  const Decoded d = decode(cbostm::viz::depth_picture(f));
  EXPECT_EQ(d.at(0, 0), cbostm::viz::kNoReturnColour);
  EXPECT_EQ(d.at(1, 0), cbostm::viz::depth_colour(1.0f, {}));
  // The ramp under the image runs from the near colour on the left to the far one on the right.
  const int ramp_y = 60 + 12, ramp_x = 12, ramp_w = 320 - 2 * 12 - 104;
  for (const int u : {8, ramp_w / 2, ramp_w - 8})
    EXPECT_LE(distance(d.at(ramp_x + u, ramp_y), cbostm::viz::turbo((u + 0.5) / ramp_w)), 6) << u;
}

TEST(DepthPicture, SvgFromTheSameDrawingAndFormatByExtension) {
  const std::string svg = cbostm::viz::depth_picture(two_walls(64, 48, 1.0f, 3.0f), {}, cbostm::viz::PictureFormat::svg);
  EXPECT_THAT(svg, ::testing::HasSubstr("<svg"));
  EXPECT_THAT(svg, ::testing::HasSubstr("width=\"320\""));  // widened to fit its key
  EXPECT_EQ(cbostm::viz::picture_format("a/b.PNG"), cbostm::viz::PictureFormat::png);
  EXPECT_EQ(cbostm::viz::picture_format("b.svg"), cbostm::viz::PictureFormat::svg);
  EXPECT_THROW((void)cbostm::viz::picture_format("b.jpg"), cbostm::Error);
}

TEST(DepthPicture, RefusesAnUnorganisedFrame) {
  cbostm::Frame f;
  f.width = 3;
  f.height = 1;
  f.source = "cloud.pcd";
  f.points.assign(3, Eigen::Vector3f(0, 0, 1));
  try {
    (void)cbostm::viz::depth_picture(f);
    FAIL() << "an unorganised frame was drawn";
  } catch (const cbostm::Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cloud.pcd"));
  }
}

}  // namespace
