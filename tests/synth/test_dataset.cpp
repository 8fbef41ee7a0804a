// What `write_dataset` leaves on disk: the layout, the truth sidecars, a site file the loader
// accepts, frames that read back, and the same bytes from the same seed.
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/synth/dataset.hpp>
#include <cbostm/synth/sensor_model.hpp>

#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace cbostm::synth {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

DatasetOptions small(const fs::path& out) {
  DatasetOptions o;
  o.out = out;
  o.seed = 4;
  o.train = 2;
  o.test = 1;
  o.scenes = {"door", "extinguisher"};
  o.robots = 2;
  o.sensor.width = 160;  // small frames keep the test quick; the layout does not depend on size
  o.sensor.height = 120;
  return o;
}

TEST(SynthDataset, WritesTheLayoutTruthAndALoadableSite) {
  const test::TempDir tmp;
  const fs::path out = tmp / "ds";
  const DatasetSummary s = write_dataset(small(out));
  EXPECT_EQ(s.objects, 3u);  // door_101, door_102, extinguisher_301
  EXPECT_EQ(s.train_frames, 2u * (5 + 5 + 2));
  EXPECT_EQ(s.test_frames, 1u * (5 + 5 + 3));

  const Site site = load_site(out / "site.yaml");
  ASSERT_EQ(site.robots.size(), 2u);
  ASSERT_EQ(site.objects.size(), 3u);
  const ObjectSpec& ext = site.object("extinguisher_301");
  EXPECT_EQ(ext.on_reject, "obstructed");
  EXPECT_EQ(ext.reject_below.kind, RejectRule::Kind::automatic);
  EXPECT_EQ(site.object("door_101").labels.size(), 5u);

  // Train frames alternate robots and count up in generation order.
  EXPECT_TRUE(fs::exists(out / "train/door_101/closed/r1_000000.pcd"));
  EXPECT_TRUE(fs::exists(out / "train/door_101/closed/r1_000000.truth.yaml"));
  EXPECT_TRUE(fs::exists(out / "train/door_101/closed/r2_000001.pcd"));
  EXPECT_FALSE(fs::exists(out / "train/extinguisher_301/obstructed"));
  ASSERT_TRUE(fs::is_directory(out / "test/extinguisher_301/obstructed"));
  EXPECT_TRUE(fs::exists(out / "synth.yaml"));

  // Every frame has its truth beside it, and nothing else is in the label folders.
  for (const auto& e : fs::recursive_directory_iterator(out / "test")) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    const bool pcd = e.path().extension() == ".pcd";
    const bool truth = name.size() > 11 && name.substr(name.size() - 11) == ".truth.yaml";
    EXPECT_TRUE(pcd || truth) << e.path();
    if (pcd) {
      fs::path t = e.path();
      t.replace_extension(".truth.yaml");
      EXPECT_TRUE(fs::exists(t)) << t;
    }
  }
  for (const auto& e : fs::directory_iterator(out / "test/extinguisher_301/obstructed")) {
    if (e.path().extension() != ".yaml") continue;
    const std::string t = slurp(e.path());
    EXPECT_NE(t.find("object: extinguisher_301\n"), std::string::npos);
    EXPECT_NE(t.find("label: obstructed\n"), std::string::npos);
    EXPECT_NE(t.find("occluder: "), std::string::npos);
    EXPECT_NE(t.find("sensor_pose: { xyz: ["), std::string::npos);
  }
  const std::string door_truth = slurp(out / "train/door_101/open_45/r1_000004.truth.yaml");
  EXPECT_NE(door_truth.find("angle: "), std::string::npos);
  EXPECT_NE(door_truth.find("pose: { xyz: "), std::string::npos);

  // Frames read back organised, with VIEWPOINT = the believed base pose times the nominal mount.
  const Frame f = read_frame(out / "train/door_101/closed/r2_000001.pcd");
  EXPECT_EQ(f.width, 160u);
  EXPECT_EQ(f.height, 120u);
  EXPECT_NEAR(f.W_T_S.translation().z(), 1.05, 1e-4);
}

TEST(SynthDataset, SameSeedSameBytesOtherSeedOtherFrames) {
  const test::TempDir tmp;
  DatasetOptions a = small(tmp / "a");
  DatasetOptions b = small(tmp / "b");
  DatasetOptions c = small(tmp / "c");
  c.seed = 5;
  for (auto* o : {&a, &b, &c}) {
    o->scenes = {"window"};
    o->train = 1;
    o->test = 1;
    write_dataset(*o);
  }
  const std::string frame = "test/window_201/open/r1_000002.pcd";
  EXPECT_EQ(slurp(tmp / "a" / frame), slurp(tmp / "b" / frame));
  EXPECT_NE(slurp(tmp / "a" / frame), slurp(tmp / "c" / frame));
  EXPECT_EQ(slurp(tmp / "a/site.yaml"), slurp(tmp / "b/site.yaml"));
}

TEST(SynthDataset, RefusesANonEmptyDirectoryWithoutForce) {
  const test::TempDir tmp;
  tmp.write("ds/keep.txt", "mine");
  DatasetOptions o = small(tmp / "ds");
  o.scenes = {"window"};
  o.train = 0;
  o.test = 1;
  EXPECT_THROW(write_dataset(o), Error);
  o.force = true;
  EXPECT_NO_THROW(write_dataset(o));
  EXPECT_TRUE(fs::exists(tmp / "ds/keep.txt"));
}

TEST(SynthDataset, SensorFileOverridesDefaultsAndRejectsUnknownKeys) {
  const test::TempDir tmp;
  const SensorModel s = load_sensor_model(tmp.write("astra.yaml", "noise_k: 2.0e-3\nwidth: 320\n"));
  EXPECT_DOUBLE_EQ(s.noise_k, 2.0e-3);
  EXPECT_EQ(s.width, 320);
  EXPECT_DOUBLE_EQ(s.fov_h_deg, 60.0);
  try {
    (void)load_sensor_model(tmp.write("bad.yaml", "noise_k: 1e-3\nnoise_kk: 2\n"));
    FAIL() << "unknown key accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("noise_kk"), std::string::npos) << e.what();
  }
}

TEST(SynthDataset, PatrolStreamIsTimeOrderedWithChanges) {
  const test::TempDir tmp;
  PatrolOptions o;
  o.out = tmp / "patrol";
  o.hours = 0.1;
  o.train = 1;
  o.scenes = {"window", "extinguisher"};
  o.visit_seconds = 60.0;
  o.change_per_hour = 20.0;
  o.sensor.width = 80;
  o.sensor.height = 60;
  const PatrolSummary s = write_patrol(o);
  EXPECT_EQ(s.template_frames, 4u);  // open, closed, present, missing
  EXPECT_EQ(s.stream_frames, 3u * 6u);
  EXPECT_TRUE(fs::exists(o.out / "site.yaml"));
  EXPECT_TRUE(fs::exists(o.out / "templates-train/window_201/open"));
  const std::string changes = slurp(o.out / "stream/changes.yaml");
  EXPECT_NE(changes.find("initial:"), std::string::npos);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(o.out / "stream/r2"))
    if (e.path().extension() == ".pcd") names.push_back(e.path().stem().string());
  ASSERT_EQ(names.size(), 6u);
  std::sort(names.begin(), names.end());
  for (std::size_t i = 1; i < names.size(); ++i) EXPECT_LT(std::stod(names[i - 1]), std::stod(names[i]));
}

}  // namespace
}  // namespace cbostm::synth
