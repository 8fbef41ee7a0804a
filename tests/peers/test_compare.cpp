// cbostm and its peers on a tiny simulated split, through the library and through `cboscan peers`.
#include <cbostm/core/error.hpp>
#include <cbostm/peers/compare.hpp>
#include <cbostm/synth/dataset.hpp>

#include <gtest/gtest.h>

#include "run_command.hpp"
#include "temp_dir.hpp"

#include <filesystem>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

// Two training frames and one test frame per extinguisher label, no passers-by, one robot.
class TinySplit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("cbostm-peers-split-" + std::to_string(::getpid())));
    cbostm::synth::DatasetOptions o;
    o.out = *dir_;
    o.seed = 4;
    o.train = 2;
    o.test = 1;
    o.scenes = {"extinguisher"};
    o.robots = 1;
    o.person_probability = 0.0;
    o.clutter_probability = 0.0;
    o.force = true;
    (void)cbostm::synth::write_dataset(o);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
  }
  static cbostm::peers::PeerOptions quick() {
    cbostm::peers::PeerOptions p;
    p.pointnet_options.points = 64;
    p.pointnet_options.epochs = 3;
    p.pointnet_options.batch_size = 4;
    return p;
  }
  static fs::path* dir_;
};
fs::path* TinySplit::dir_ = nullptr;

TEST_F(TinySplit, EveryMethodScoresTheSameFrames) {
  const auto c = cbostm::peers::compare_peers(*dir_, quick());
  EXPECT_EQ(c.train_frames, 4U);         // present, missing x 2
  EXPECT_EQ(c.test_frames, 2U);          // present, missing
  EXPECT_EQ(c.skipped_frames, 1U);       // obstructed has no training frame
  ASSERT_EQ(c.methods.size(), cbostm::peers::pointnet_available() ? 3U : 2U);
  EXPECT_EQ(c.methods[0].method, "cbostm");
  EXPECT_EQ(c.methods[1].method, "esf-nn");
  for (const auto& m : c.methods) {
    ASSERT_EQ(m.predictions.size(), c.test_frames) << m.method;
    EXPECT_EQ(m.frame_seconds.size(), c.test_frames) << m.method;
    for (std::size_t i = 0; i < m.predictions.size(); ++i) {
      EXPECT_EQ(m.predictions[i].file, c.methods[0].predictions[i].file);
      EXPECT_EQ(m.predictions[i].model, "extinguisher");
    }
    ASSERT_EQ(m.metrics.models.size(), 1U);
  }
  // The clean present/missing case is easy for the template matcher.
  EXPECT_DOUBLE_EQ(c.methods[0].metrics.models[0].accuracy, 1.0);

  const std::string table = cbostm::peers::peers_table(c);
  EXPECT_NE(table.find("Accuracy (%)"), std::string::npos);
  EXPECT_NE(table.find("esf-nn"), std::string::npos);
  EXPECT_NE(cbostm::peers::peers_json(c).find("\"frame_ms\""), std::string::npos);
}

TEST_F(TinySplit, UntrainedLabelsCanBeKeptAndOnlyTheMatcherCanGetThemRight) {
  auto p = quick();
  p.pointnet = false;
  p.skip_untrained_labels = false;
  const auto c = cbostm::peers::compare_peers(*dir_, p);
  EXPECT_EQ(c.test_frames, 3U);
  EXPECT_EQ(c.skipped_frames, 0U);
  ASSERT_EQ(c.methods.size(), 2U);
  for (const auto& pr : c.methods[1].predictions) EXPECT_NE(pr.predicted, "obstructed");
}

TEST_F(TinySplit, AMissingDatasetIsAnError) {
  EXPECT_THROW((void)cbostm::peers::compare_peers(*dir_ / "nope"), cbostm::Error);
}

TEST_F(TinySplit, CommandPrintsTheTableAndWritesItsFiles) {
  const cbostm::test::TempDir out;
  const auto r = cbostm::test::run_command(std::string(CBOSTM_CBOSCAN) + " peers " + dir_->string() +
                                           " --no-pointnet --quiet --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("cbostm"), std::string::npos);
  EXPECT_NE(r.out.find("esf-nn"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "peers.md"));
  EXPECT_TRUE(fs::exists(out / "peers.json"));
  EXPECT_TRUE(fs::exists(out / "predictions-cbostm.csv"));
  EXPECT_TRUE(fs::exists(out / "predictions-esf-nn.csv"));

  const auto bad = cbostm::test::run_command(std::string(CBOSTM_CBOSCAN) + " peers " + (*dir_ / "nope").string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("nope"), std::string::npos);
}

}  // namespace
