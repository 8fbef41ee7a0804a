// cboscan show on the real office1 Kinect frame: a PNG and an SVG of what the classifier saw, and
// one clear error for what cannot be drawn.
#include "run_command.hpp"
#include "temp_dir.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace {

using ::testing::HasSubstr;
using cbostm::test::run_command;

const std::filesystem::path kOffice = std::filesystem::path(CBOSTM_EXTERNAL_DATA) / "pcl-test-kinect/office1.pcd";
const std::filesystem::path kSite = std::filesystem::path(CBOSTM_SOURCE_DIR) / "docs/examples/office1/site.yaml";

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string show(const std::filesystem::path& out, const std::string& object = "office_door") {
  return std::string(CBOSTM_CBOSCAN) + " show " + kOffice.string() + " --site " + kSite.string() + " --object " + object +
         " --out " + out.string();
}

TEST(ShowCli, DrawsTheRealFrameAsPngAndSvg) {
  if (!std::filesystem::exists(kOffice)) GTEST_SKIP() << kOffice << " not present";
  cbostm::test::TempDir dir;
  const auto r = run_command(show(dir.path() / "door.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("office_door closed (score 1.000)"));
  const std::string png = slurp(dir.path() / "door.png");
  ASSERT_GT(png.size(), 1000U);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // 640 px wide (the frame), taller than the frame: the key, the figures and three rows of cells.
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 640U);
  EXPECT_GT(be32(20), 480U + 300U);

  ASSERT_EQ(run_command(show(dir.path() / "door.svg")).exit_code, 0);
  const std::string svg = slurp(dir.path() / "door.svg");
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 2) << "temporary files left behind";
}

TEST(ShowCli, RefusesWhatItCannotDrawWithOneMessage) {
  if (!std::filesystem::exists(kOffice)) GTEST_SKIP() << kOffice << " not present";
  cbostm::test::TempDir dir;
  auto r = run_command(show(dir.path() / "door.jpg"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("door.jpg: a picture is written as .png or .svg"));
  r = run_command(show(dir.path() / "x.png", "no_such_object"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("no_such_object"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "door.jpg"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "x.png"));
}

}  // namespace
