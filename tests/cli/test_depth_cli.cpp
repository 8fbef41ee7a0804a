// cboscan on depth images: the same labels and scores from a frame read as PCD and as a 16-bit
// PNG + camera_info YAML + --sensor-pose (frames of the simulated window dataset, whose sensor
// quantises depth to 1 mm, so a millimetre PNG holds them exactly); and the messages and exit
// status of each wrong or missing piece.
#include <cbostm/core/rotation.hpp>
#include <cbostm/io/depth_image.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/synth/sensor_model.hpp>

#include "run_command.hpp"
#include "temp_dir.hpp"
#include "template_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using cbostm::test::run_command;

const std::string kCboscan = CBOSTM_CBOSCAN;

#define EXPECT_HAS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

// The path in single quotes for the shell (built by appending: GCC 12 warns falsely on "'" + s + "'").
std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string camera_info_yaml(const cbostm::PinholeIntrinsics& K) {
  std::ostringstream s;
  s.precision(17);
  s << "image_width: " << K.width << "\nimage_height: " << K.height << "\ncamera_name: synth\ncamera_matrix:\n"
    << "  rows: 3\n  cols: 3\n  data: [" << K.fx << ", 0, " << K.cx << ", 0, " << K.fy << ", " << K.cy << ", 0, 0, 1]\n";
  return s.str();
}

cbostm::PinholeIntrinsics synth_camera() {
  const cbostm::synth::SensorModel s;
  return {static_cast<std::uint32_t>(s.width), static_cast<std::uint32_t>(s.height), s.fx(), s.fy(), s.cx(), s.cy()};
}

// The frame's z in millimetres as a u16 image; checks on the way that the frame is the pinhole
// image of `K` (x, y on the pixel's ray) and that its depths are whole millimetres.
cbostm::DepthImage millimetre_image(const cbostm::Frame& f, const cbostm::PinholeIntrinsics& K) {
  cbostm::DepthImage image;
  image.width = f.width;
  image.height = f.height;
  image.row_step = std::size_t{f.width} * 2;
  image.data.assign(image.row_step * f.height, 0);
  for (std::uint32_t v = 0; v < f.height; ++v) {
    for (std::uint32_t u = 0; u < f.width; ++u) {
      const Eigen::Vector3f& p = f.points[std::size_t{v} * f.width + u];
      if (!p.allFinite()) continue;
      const double mm = std::round(p.z() * 1000.0);
      EXPECT_NEAR(p.z(), mm / 1000.0, 1e-6) << "not whole millimetres at " << u << "," << v;
      EXPECT_NEAR(p.x(), (u - K.cx) * p.z() / K.fx, 1e-5) << "not on the pixel's ray at " << u << "," << v;
      const auto d = static_cast<std::uint16_t>(mm);
      std::memcpy(image.data.data() + (std::size_t{v} * f.width + u) * 2, &d, 2);
    }
  }
  return image;
}

std::string sensor_pose_arg(const Eigen::Isometry3d& W_T_S) {
  const Eigen::Vector3d t = W_T_S.translation();
  const Eigen::Vector3d rpy = cbostm::rpy_deg_from_rotation(W_T_S.linear());
  std::ostringstream s;
  s.precision(17);
  s << t.x() << "," << t.y() << "," << t.z() << "," << rpy.x() << "," << rpy.y() << "," << rpy.z();
  return s.str();
}

struct Answer {
  std::string label;
  double score = 0;
};

// object id -> label and score, from `classify --json` lines.
std::map<std::string, Answer> answers(const std::string& json_lines) {
  std::map<std::string, Answer> out;
  std::istringstream in(json_lines);
  for (std::string line; std::getline(in, line);) {
    auto value = [&](const std::string& key) {
      const auto at = line.find("\"" + key + "\":");
      if (at == std::string::npos) return std::string();
      std::size_t i = at + key.size() + 3;
      if (line[i] == '"') return line.substr(i + 1, line.find('"', i + 1) - i - 1);
      return line.substr(i, line.find_first_of(",}", i) - i);
    };
    out[value("object")] = {value("label"), std::stod(value("score"))};
  }
  return out;
}

class DepthCli : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new cbostm::test::TempDir();
    cbostm::test::write_window_dataset(*dir_ / "data", 3, 4, 2);
    const auto eval = run_command("'" + kCboscan + "' eval " + q(*dir_ / "data") + " --out " + q(*dir_ / "report"));
    ASSERT_EQ(eval.exit_code, 0) << eval.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path site() { return *dir_ / "data/site.yaml"; }
  static fs::path templates() { return *dir_ / "report/templates"; }
  static std::vector<fs::path> test_frames() {
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(*dir_ / "data/test"))
      if (e.path().extension() == ".pcd") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
  }
  std::string classify(const std::string& args) const {
    const auto r = run_command("'" + kCboscan + "' classify --site " + q(site()) + " --templates " + q(templates()) +
                               " --json " + args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  }
  static cbostm::test::TempDir* dir_;
};
cbostm::test::TempDir* DepthCli::dir_ = nullptr;

TEST_F(DepthCli, PngAndIntrinsicsGiveThePcdsLabelsAndScores) {
  const cbostm::test::TempDir out;
  const cbostm::PinholeIntrinsics K = synth_camera();
  write_text(out / "camera_info.yaml", camera_info_yaml(K));
  const auto frames = test_frames();
  ASSERT_GE(frames.size(), 4U);
  std::size_t compared = 0;
  for (const auto& pcd : frames) {
    const cbostm::Frame f = cbostm::read_frame(pcd);
    const fs::path png = out / (pcd.stem().string() + ".png");
    cbostm::write_depth_png(png, millimetre_image(f, K).view());
    const auto want = answers(classify(q(pcd)));
    const auto got = answers(classify(q(png) + " --intrinsics " + q(out / "camera_info.yaml") +
                                      " --depth-scale 0.001 --sensor-pose " + sensor_pose_arg(f.W_T_S)));
    ASSERT_FALSE(want.empty()) << pcd;
    ASSERT_EQ(got.size(), want.size()) << pcd;
    for (const auto& [object, a] : want) {
      SCOPED_TRACE(pcd.string() + " " + object);
      ASSERT_TRUE(got.count(object));
      EXPECT_EQ(got.at(object).label, a.label);
      // The points agree to float rounding (depth is whole millimetres both ways), so the voxels do too.
      EXPECT_NEAR(got.at(object).score, a.score, 1e-9);
      ++compared;
    }
  }
  EXPECT_GE(compared, frames.size());
}

TEST_F(DepthCli, ADirectoryOfDepthImagesUsesTheCameraInfoBesideThem) {
  const cbostm::test::TempDir out;
  const cbostm::PinholeIntrinsics K = synth_camera();
  const fs::path pcd = test_frames().front();
  const cbostm::Frame f = cbostm::read_frame(pcd);
  write_text(out / "frames/camera_info.yaml", camera_info_yaml(K));
  cbostm::write_depth_png(out / "frames/a.png", millimetre_image(f, K).view());
  const auto want = answers(classify(q(pcd)));
  const auto got = answers(classify(q(out / "frames") + " --sensor-pose " + sensor_pose_arg(f.W_T_S)));
  ASSERT_EQ(got.size(), want.size());
  for (const auto& [object, a] : want) EXPECT_EQ(got.at(object).label, a.label) << object;
}

TEST_F(DepthCli, EachMissingOrWrongPieceIsOneMessageAndExitOne) {
  const cbostm::test::TempDir out;
  const cbostm::PinholeIntrinsics K = synth_camera();
  const cbostm::Frame f = cbostm::read_frame(test_frames().front());
  cbostm::write_depth_png(out / "a.png", millimetre_image(f, K).view());
  write_text(out / "other/small.yaml", camera_info_yaml({320, 240, 277, 277, 159.5, 119.5}));
  const std::string info = camera_info_yaml(K);
  const std::size_t height_at = info.find("image_height: 480\n");
  write_text(out / "other/no_height.yaml", info.substr(0, height_at) + info.substr(height_at + 18));
  const std::size_t tail_at = info.find(", 0, 0, 1]");
  write_text(out / "other/eight.yaml", info.substr(0, tail_at) + ", 0, 1]\n");
  write_text(out / "other/rgb.png", "\x89PNG\r\n\x1a\n");
  const std::string base = "'" + kCboscan + "' classify --site " + q(site()) + " --templates " + q(templates()) + " ";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {q(out / "a.png"), "a.png: a depth image needs intrinsics: give --intrinsics FILE, put camera_info.yaml beside it"},
      {q(out / "a.png") + " --intrinsics " + q(out / "other/small.yaml"),
       "a.png: image is 640x480 but the intrinsics are for 320x240"},
      {q(out / "a.png") + " --intrinsics " + q(out / "other/no_height.yaml"), "no_height.yaml:1: image_height: missing"},
      {q(out / "a.png") + " --intrinsics " + q(out / "other/eight.yaml"),
       "eight.yaml:7: camera_matrix.data: expected 9 numbers (a 3x3 matrix), found 8"},
      {q(out / "a.png") + " --intrinsics " + q(out / "other/absent.yaml"), "absent.yaml: no such file"},
      {q(out / "other/rgb.png") + " --intrinsics " + q(out / "other/small.yaml"), "rgb.png: bad PNG: "},
  };
  for (const auto& c : cases) {
    const auto r = run_command(base + c.args);
    EXPECT_EQ(r.exit_code, 1) << c.args << "\n" << r.err;
    EXPECT_HAS(r.err, c.message);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.out, "") << c.args;
  }
}

}  // namespace
