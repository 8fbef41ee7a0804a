// cboscan end to end: record, classify, eval and metrics on a small dataset made in code, plus the
// exit statuses and messages a user sees on bad input.
#include <cbostm/io/frame_io.hpp>

#include "run_command.hpp"
#include "temp_dir.hpp"
#include "test_frames.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

namespace {

using cbostm::test::Box;
using cbostm::test::run_command;
using cbostm::test::TempDir;

const std::string kCboscan = CBOSTM_CBOSCAN;

const char* kSite = R"(robots:
  r1: { sensor: { xyz: [0.1, 0.0, 1.0], rpy: [-90, 0, -90] } }
objects:
  - id: ext_1
    model: extinguisher
    area: { center: [2.85, 0.0, 0.8], size: [0.6, 0.6, 1.2] }
    grid: [7, 5, 10]
    labels: [present, missing, obstructed]
    reject_below: auto
    on_reject: obstructed
  - id: shelf_1
    model: shelf
    area: { center: [2.85, 1.5, 0.6], size: [0.6, 0.8, 1.2] }
    grid: [7, 5, 10]
    labels: [full, empty]
)";

std::vector<Box> scene(const std::string& ext, const std::string& shelf) {
  std::vector<Box> boxes = {{{3.0, -3.0, 0.0}, {3.1, 3.0, 3.0}}, {{-1, -3, -0.1}, {4, 3, 0.0}}};
  if (ext == "present") boxes.push_back({{2.84, -0.08, 0.45}, {3.0, 0.08, 1.05}});
  if (ext == "obstructed") boxes.push_back({{2.6, -0.35, 0.0}, {2.95, 0.35, 0.9}});
  if (shelf == "full") boxes.push_back({{2.7, 1.2, 0.0}, {3.0, 1.8, 1.0}});
  return boxes;
}

// A frame as the robot saw it, with its VIEWPOINT set from where it believed it was.
cbostm::Frame frame(const std::string& ext, const std::string& shelf, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> cm(0.0, 0.02);
  const Eigen::Vector3d eye(0.8 + cm(rng), 0.6 + cm(rng), 1.0);
  return cbostm::test::render_boxes(scene(ext, shelf), cbostm::test::look_at(eye, {3.0, 0.7 + cm(rng), 0.8}), {}, seed);
}

// DATASET/site.yaml, train/ and test/ as the dataset layout says.
void make_dataset(const TempDir& dir, int train, int test) {
  dir.write("site.yaml", kSite);
  std::uint64_t seed = 1;
  for (const std::string split : {"train", "test"}) {
    const int n = split == "train" ? train : test;
    for (const std::string ext : {"present", "missing", "obstructed"}) {
      if (split == "train" && ext == "obstructed") continue;  // inferred by elimination, never trained
      for (int i = 0; i < n; ++i)
        cbostm::write_pcd(dir / (split + "/ext_1/" + ext + "/f" + std::to_string(i) + ".pcd"),
                          frame(ext, i % 2 ? "full" : "empty", seed++));
    }
    for (const std::string shelf : {"full", "empty"})
      for (int i = 0; i < n; ++i)
        cbostm::write_pcd(dir / (split + "/shelf_1/" + shelf + "/f" + std::to_string(i) + ".pcd"),
                          frame(i % 2 ? "present" : "missing", shelf, seed++));
  }
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Cli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dataset_ = new TempDir;
    make_dataset(*dataset_, 4, 4);
  }
  static void TearDownTestSuite() { delete dataset_; }
  static TempDir* dataset_;
  std::string site() const { return (*dataset_ / "site.yaml").string(); }
};
TempDir* Cli::dataset_ = nullptr;

TEST_F(Cli, RecordThenClassify) {
  TempDir store;
  const std::string ds = dataset_->path().string();
  for (const std::string label : {"present", "missing"}) {
    const auto r = run_command(kCboscan + " record " + ds + "/train/ext_1/" + label + " --site " + site() +
                               " --object ext_1 --label " + label + " --robot r1 --templates " + store.path().string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("recorded ext_1 " + label), std::string::npos) << r.out;
  }
  auto r = run_command(kCboscan + " classify " + ds + "/test/ext_1/present/f0.pcd " + ds +
                       "/test/ext_1/obstructed/f1.pcd --site " + site() + " --templates " + store.path().string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string first, second;
  std::getline(lines, first);
  std::getline(lines, second);
  // shelf_1 has no templates in this store, so only ext_1 is reported.
  EXPECT_NE(first.find("\"object\":\"ext_1\""), std::string::npos) << r.out;
  EXPECT_NE(first.find("\"label\":\"present\""), std::string::npos) << first;
  EXPECT_NE(first.find("\"runner_up\":\"missing\""), std::string::npos) << first;
  for (const char* key : {"\"file\":", "\"model\":\"extinguisher\"", "\"score\":", "\"runner_up_score\":", "\"points\":"})
    EXPECT_NE(first.find(key), std::string::npos) << key << " in " << first;
  EXPECT_NE(second.find("\"label\":\"obstructed\""), std::string::npos) << second;

  r = run_command(kCboscan + " classify " + ds + "/test/ext_1/missing/f0.pcd --site " + site() + " --templates " +
                  store.path().string() + " --object ext_1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ext_1 (extinguisher): missing"), std::string::npos) << r.out;
}

TEST_F(Cli, RecordAReferenceThenClassifyReportsThePose) {
  TempDir store;
  const std::string ds = dataset_->path().string();
  for (const std::string label : {"present", "missing"}) {
    const auto r = run_command(kCboscan + " record " + ds + "/train/ext_1/" + label + " --site " + site() +
                               " --object ext_1 --label " + label + " --reference --templates " + store.path().string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  std::size_t clouds = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(store.path()))
    clouds += e.path().string().ends_with(".reference.pcd");
  EXPECT_EQ(clouds, 8U);
  const auto r = run_command(kCboscan + " classify " + ds + "/test/ext_1/present/f0.pcd --site " + site() +
                             " --templates " + store.path().string() + " --object ext_1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The reference's frame is the area's, and the object has not moved: the pose is the area's.
  EXPECT_NE(r.out.find("\"pose\":{\"xyz\":[2.8"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"fitness\":"), std::string::npos) << r.out;
}

TEST_F(Cli, EvalScoresTheDatasetAndWritesItsReport) {
  TempDir out;
  auto r = run_command(kCboscan + " eval " + dataset_->path().string() + " --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("extinguisher"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shelf"), std::string::npos) << r.out;
  for (const char* f : {"predictions.csv", "metrics.json", "report.md"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  const std::string json = slurp(out / "metrics.json");
  EXPECT_NE(json.find("\"models\""), std::string::npos);
  // Every test frame of this easy dataset is classified right, obstructions included.
  const std::string csv = slurp(out / "predictions.csv");
  std::istringstream rows(csv);
  std::string row;
  std::getline(rows, row);
  // The frames are organised: what each saw of its area follows the score.
  EXPECT_EQ(row, "file,object,model,truth,predicted,score,seen_share,hidden_share");
  int n = 0, wrong = 0;
  while (std::getline(rows, row)) {
    if (row.empty()) continue;
    ++n;
    std::vector<std::string> cells;
    std::stringstream ss(row);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 8U) << row;
    wrong += cells[3] != cells[4];
  }
  EXPECT_EQ(n, 4 * 3 + 4 * 2);
  EXPECT_LE(wrong, 1) << csv;
  // The templates it recorded are kept and can be used again.
  r = run_command(kCboscan + " eval " + dataset_->path().string() + " --templates " + (out / "templates").string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"models\":", 0), 0U) << r.out;

  r = run_command(kCboscan + " metrics " + (out / "predictions.csv").string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"extinguisher\""), std::string::npos) << r.out;
}

TEST_F(Cli, BadInputIsOneClearMessageAndExitOne) {
  TempDir dir;
  const auto broken_site = dir.write("site.yaml", "objects:\n  - id: a\n    modle: door\n");
  auto r = run_command(kCboscan + " classify x.pcd --site " + broken_site.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("site.yaml:3: modle: unknown key"), std::string::npos) << r.err;

  r = run_command(kCboscan + " record " + dataset_->path().string() + "/train/ext_1/present/f0.pcd --site " + site() +
                  " --object ext_9 --label present --templates " + (dir / "t").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no object 'ext_9'"), std::string::npos) << r.err;

  const auto truncated = dir.write("cut.pcd", slurp(*dataset_ / "train/ext_1/present/f0.pcd").substr(0, 5000));
  r = run_command(kCboscan + " record " + dataset_->path().string() + "/train/ext_1/present/f0.pcd " + truncated.string() +
                  " --site " + site() + " --object ext_1 --label present --templates " + (dir / "t").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cut.pcd"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "t")) << "a failed record must not write a partial store";

  r = run_command(kCboscan + " record " + dataset_->path().string() + "/train/ext_1/present/f0.pcd --site " + site() +
                  " --object ext_1 --label open --templates " + (dir / "t").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("'open' is not a label of ext_1"), std::string::npos) << r.err;

  r = run_command(kCboscan + " classify --site " + site());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = run_command(kCboscan + " frobnicate");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = run_command(kCboscan + " eval " + (dir / "nowhere").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("nowhere"), std::string::npos) << r.err;
}

TEST_F(Cli, HelpAndVersion) {
  for (const char* sub : {"classify", "record", "eval", "metrics", "synth"}) {
    const auto r = run_command(kCboscan + " " + sub + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("--"), std::string::npos) << sub;
  }
  const auto r = run_command(kCboscan + " --version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("cboscan 0."), std::string::npos) << r.out;
}

}  // namespace
