// cboscan on rosbags: the sample dataset's frames written as a bag with their TF give the same
// labels and scores as the PCD files; bad bags are one message and exit 1 with nothing printed;
// patrol records a bad message as skipped and goes on; `bag info` lists the topics.
#include <cbostm/bag/bag_frames.hpp>
#include <cbostm/map/bag_truth.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/match/site.hpp>

#include "bag_test_util.hpp"
#include "bag_writer.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"
#include "test_frames.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <tuple>

namespace cbostm::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kCboscan = CBOSTM_CBOSCAN;
const std::string kTopic = "/camera/depth/points";

// Built up in steps: GCC 12 warns (-Wrestrict, a false positive) on "'" + s + "'".
std::string quoted(const fs::path& p) {
  std::string out = "'";
  out += p.string();
  out += '\'';
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The line without its "file" field: what the frame was classified as.
std::string answer(const std::string& json_line) {
  const auto at = json_line.find("\"file\":\"");
  if (at == std::string::npos) return json_line;
  const auto end = json_line.find("\",", at + 8);
  return json_line.substr(0, at) + json_line.substr(end + 2);
}

// The sample dataset's generator (`cboscan synth --seed 1`), cut to 3 train and 2 test frames per
// object and label to keep the suite quick, its templates as `cboscan eval` records them.
class BagCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!bag_support_built()) return;
    data_ = new TempDir;
    const auto synth = run_command(kCboscan + " synth --out " + quoted(data_->path() / "sample") + " --seed 1 --train 3 --test 2");
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    const auto eval = run_command(kCboscan + " eval " + quoted(data_->path() / "sample") + " --out " +
                                  quoted(data_->path() / "report"));
    ASSERT_EQ(eval.exit_code, 0) << eval.err;
  }
  static void TearDownTestSuite() {
    delete data_;
    data_ = nullptr;
  }
  void SetUp() override {
    if (!bag_support_built()) GTEST_SKIP() << "built without rosbag support (CBOSTM_WITH_ROS=OFF)";
  }
  static fs::path sample() { return data_->path() / "sample"; }
  static std::string site_and_templates() {
    return " --site " + quoted(sample() / "site.yaml") + " --templates " + quoted(data_->path() / "report/templates");
  }
  static TempDir* data_;
  TempDir dir;
};
TempDir* BagCli::data_ = nullptr;

// Every test frame (30), in path order.
std::vector<fs::path> test_frames(const fs::path& sample) {
  std::vector<fs::path> all;
  for (const auto& e : fs::recursive_directory_iterator(sample / "test"))
    if (e.is_regular_file() && e.path().extension() == ".pcd") all.push_back(e.path());
  std::sort(all.begin(), all.end());
  return all;
}

// The frames as a robot would record them: the robot's base pose W_T_R on /tf at each frame's
// stamp, the sensor's mount R_T_S (the site file's) on /tf_static, and the cloud in the sensor's
// frame, its W_T_S = W_T_R * R_T_S being the PCD's VIEWPOINT.
void write_dataset_bag(const fs::path& bag, const std::vector<fs::path>& frames, const Site& site) {
  BagWriter writer(bag.string());
  std::set<std::string> mounted;
  for (std::uint32_t i = 0; i < frames.size(); ++i) {
    const Frame frame = read_frame(frames[i]);
    const std::string robot = frames[i].filename().string().substr(0, frames[i].filename().string().find('_'));
    const Eigen::Isometry3d& R_T_S = site.robot(robot).R_T_S;
    if (mounted.insert(robot).second)
      writer.transform(robot + "/base_link", robot + "/camera_depth_optical_frame", R_T_S, stamp(1000, 0), true);
    const auto at = stamp(1000 + i, 0);
    writer.transform("map", robot + "/base_link", frame.W_T_S * R_T_S.inverse(), at, false);
    writer.cloud(kTopic, cloud_message(frame, stamp(1000 + i, 0, robot + "/camera_depth_optical_frame"),
                                       {true, false, false, false}));
  }
}

TEST_F(BagCli, ClassifyGivesTheSameAnswersAsThePcdFrames) {
  const std::vector<fs::path> frames = test_frames(sample());
  ASSERT_GE(frames.size(), 25U);
  const Site site = load_site(sample() / "site.yaml");
  const fs::path bag = dir / "patrol.bag";
  write_dataset_bag(bag, frames, site);

  std::string files;
  for (const auto& f : frames) {
    files += ' ';
    files += quoted(f);
  }
  const auto pcd = run_command(kCboscan + " classify" + files + site_and_templates() + " --json");
  ASSERT_EQ(pcd.exit_code, 0) << pcd.err;
  const auto from_bag = run_command(kCboscan + " classify " + quoted(bag) + site_and_templates() + " --json --topic " + kTopic);
  ASSERT_EQ(from_bag.exit_code, 0) << from_bag.err;
  const auto want = lines_of(pcd.out), got = lines_of(from_bag.out);
  ASSERT_EQ(got.size(), want.size());
  ASSERT_GE(got.size(), frames.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(answer(got[i]), answer(want[i])) << i;
  // Each line names its message, and the messages come in the order they were written.
  EXPECT_THAT(got.front(), HasSubstr("\"file\":\"" + bag.string() + ":" + kTopic + "@1000.000000000\""));
  EXPECT_THAT(got.back(), HasSubstr(kTopic + "@" + std::to_string(1000 + frames.size() - 1) + ".000000000\""));
  // The text output too, and --topic may be left out when the bag has one cloud topic.
  const auto text = run_command(kCboscan + " classify " + quoted(bag) + site_and_templates());
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_EQ(lines_of(text.out).size(), got.size());
  EXPECT_THAT(text.out, HasSubstr(bag.string() + ":" + kTopic + "@1000.000000000  "));
}

// A patrol over a bag with its truth file (X.bag.truth.yaml) is scored as `cboscan eval` scores the
// same frames: the map's export, read by `cboscan metrics`, gives eval's tables.
TEST_F(BagCli, PatrolOverABagWithItsTruthScoresAsEvalOnThePcds) {
  const std::vector<fs::path> frames = test_frames(sample());
  const Site site = load_site(sample() / "site.yaml");
  const fs::path bag = dir / "patrol.bag";
  write_dataset_bag(bag, frames, site);
  {
    std::ofstream truth(bag_truth_path(bag));
    for (std::size_t i = 0; i < frames.size(); ++i)  // test/<object>/<label>/<frame>
      truth << "- { stamp: " << 1000 + i << ", object: " << frames[i].parent_path().parent_path().filename().string()
            << ", label: " << frames[i].parent_path().filename().string() << " }\n";
  }
  const auto patrol = run_command(kCboscan + " patrol --quiet " + quoted(bag) + " --map " + quoted(dir / "map.db") +
                                  site_and_templates() + " --topic " + kTopic);
  ASSERT_EQ(patrol.exit_code, 0) << patrol.err;
  const auto csv = run_command(kCboscan + " map export --map " + quoted(dir / "map.db") + " --format csv --out " +
                               quoted(dir / "bag.csv"));
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const auto from_bag = run_command(kCboscan + " metrics " + quoted(dir / "bag.csv"));
  const auto from_eval = run_command(kCboscan + " metrics " + quoted(data_->path() / "report/predictions.csv"));
  ASSERT_EQ(from_bag.exit_code, 0) << from_bag.err;
  ASSERT_EQ(from_eval.exit_code, 0) << from_eval.err;
  EXPECT_EQ(from_bag.out, from_eval.out);
  EXPECT_THAT(from_bag.out, HasSubstr("extinguisher"));
  // A malformed truth file refuses the bag, naming the file and the line.
  std::ofstream(bag_truth_path(bag)) << "- { from: 5, to: 1, object: door_101, label: closed }\n";
  const auto bad = run_command(kCboscan + " patrol " + quoted(bag) + " --map " + quoted(dir / "map2.db") +
                               site_and_templates() + " --topic " + kTopic);
  EXPECT_EQ(bad.exit_code, 0) << bad.err;
  EXPECT_THAT(bad.err, HasSubstr(bag_truth_path(bag).string() + ":1"));
  EXPECT_THAT(bad.err, HasSubstr("0 frames processed, 1 skipped"));
}

TEST_F(BagCli, PatrolRecordsABadMessageAndGoesOn) {
  std::vector<fs::path> frames = test_frames(sample());
  frames.resize(3);
  const Site site = load_site(sample() / "site.yaml");
  const fs::path bag = dir / "patrol.bag";
  write_dataset_bag(bag, frames, site);
  {
    // One more message, of a frame the bag has no TF for.
    BagWriter writer((dir / "lost.bag").string());
    writer.cloud(kTopic, cloud_message(read_frame(frames[0]), stamp(2000, 0, "r9/camera_depth_optical_frame")));
  }
  const auto r = run_command(kCboscan + " patrol " + quoted(bag) + " " + quoted(dir / "lost.bag") + " --map " +
                             quoted(dir / "map.db") + site_and_templates() + " --topic " + kTopic);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("skipped " + (dir / "lost.bag").string() + ":" + kTopic +
                               "@2000.000000000: " + (dir / "lost.bag").string() + ":" + kTopic +
                               "@2000.000000000: no transform from 'r9/camera_depth_optical_frame'"));
  EXPECT_THAT(r.err, HasSubstr("3 frames processed, 1 skipped, 0 already in the map"));
  // Restarted on the same bags, nothing is counted twice.
  const auto again = run_command(kCboscan + " patrol " + quoted(bag) + " " + quoted(dir / "lost.bag") + " --map " +
                                 quoted(dir / "map.db") + site_and_templates() + " --topic " + kTopic);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_THAT(again.err, HasSubstr("0 frames processed, 0 skipped, 4 already in the map"));
}

TEST_F(BagCli, BagInfoListsTopicsTypesAndCounts) {
  const fs::path bag = dir / "info.bag";
  write_dataset_bag(bag, {test_frames(sample()).front()}, load_site(sample() / "site.yaml"));
  const auto r = run_command(kCboscan + " bag info " + quoted(bag));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::StartsWith(bag.string() + "\n"));
  EXPECT_THAT(r.out, ::testing::ContainsRegex("  /camera/depth/points +1  sensor_msgs/PointCloud2\n"));
  EXPECT_THAT(r.out, ::testing::ContainsRegex("  /tf +1  tf2_msgs/TFMessage\n"));
  EXPECT_THAT(r.out, ::testing::ContainsRegex("  /tf_static +1  tf2_msgs/TFMessage\n"));
}

// One message, exit status 1 and nothing on stdout for each kind of bad bag, even after a good frame.
TEST_F(BagCli, BadBagsAreOneMessageAndExitOne) {
  const fs::path good_pcd = test_frames(sample()).front();
  const Frame frame = read_frame(good_pcd);
  const auto write = [&](const std::string& name, const std::function<void(BagWriter&)>& fill) {
    const fs::path p = dir / name;
    BagWriter writer(p.string());
    fill(writer);
    return p;
  };
  const fs::path no_tf = write("no_tf.bag", [&](BagWriter& w) { w.cloud(kTopic, cloud_message(frame, stamp(5, 0, "cam"))); });
  const bag::ImageMessage rgb = small_image(stamp(5, 0, "cam"), "rgb8");
  const bag::CameraInfoMessage info = vga_camera_info(rgb.header);
  const fs::path rgb8 = write("rgb8.bag", [&](BagWriter& w) {
    w.transform("map", "cam", Eigen::Isometry3d::Identity(), stamp(5, 0), true);
    w.camera_info("/camera/rgb/camera_info", info);
    w.image("/camera/rgb/image_raw", rgb);
  });
  const bag::ImageMessage depth = small_image(stamp(5, 0, "cam"), "16UC1");
  const fs::path sizes = write("sizes.bag", [&](BagWriter& w) {
    w.transform("map", "cam", Eigen::Isometry3d::Identity(), stamp(5, 0), true);
    w.camera_info("/camera/depth/camera_info", info);
    w.image("/camera/depth/image_raw", depth);
  });
  std::ifstream in(no_tf, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path truncated = dir / "truncated.bag";
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);

  const std::vector<std::tuple<fs::path, std::string, std::string>> cases = {
      {no_tf, kTopic, no_tf.string() + ":" + kTopic + "@5.000000000: no transform from 'cam' to the world frame 'map'"},
      {no_tf, "/nope", no_tf.string() + ": no topic '/nope' in this bag (topics: " + kTopic},
      {truncated, kTopic, truncated.string() + ": not a readable ROS bag: "},
      {rgb8, "/camera/rgb/image_raw",
       rgb8.string() + ":/camera/rgb/image_raw@5.000000000: Image encoding 'rgb8' is not a depth encoding"},
      {sizes, "/camera/depth/image_raw",
       sizes.string() + ":/camera/depth/image_raw@5.000000000: the image is 4 x 3 but its CameraInfo on "
                        "/camera/depth/camera_info says 640 x 480"},
  };
  for (const auto& [bag, topic, message] : cases) {
    SCOPED_TRACE(bag.string() + " " + topic);
    const auto r = run_command(kCboscan + " classify " + quoted(good_pcd) + " " + quoted(bag) + site_and_templates() +
                               " --topic " + topic);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.out, "");
    EXPECT_THAT(r.err, HasSubstr("cboscan: error: " + message));
    EXPECT_EQ(lines_of(r.err).size(), 1U) << r.err;
  }
}

}  // namespace
}  // namespace cbostm::test
