// Spatial template matching end to end on organised 640x480 frames with noise, missing returns and
// a robot that never stops in exactly the same place.
#include <cbostm/match/classifier.hpp>
#include <cbostm/core/error.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/match/recorder.hpp>

#include "temp_dir.hpp"
#include "test_frames.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

using cbostm::test::Box;
using cbostm::test::TempDir;

const char* kSite = R"(objects:
  - id: ext_1
    model: extinguisher
    area: { center: [2.85, 0.0, 0.8], size: [0.6, 0.6, 1.2] }
    grid: [7, 5, 10]
    labels: [present, missing, obstructed]
    reject_below: auto
    on_reject: obstructed
)";

std::vector<Box> scene(const std::string& state) {
  std::vector<Box> boxes = {{{3.0, -3.0, 0.0}, {3.1, 3.0, 3.0}},  // wall
                            {{-1, -3, -0.1}, {4, 3, 0.0}}};       // floor
  if (state == "present") boxes.push_back({{2.84, -0.08, 0.45}, {3.0, 0.08, 1.05}});  // extinguisher body
  if (state == "obstructed") boxes.push_back({{2.6, -0.35, 0.0}, {2.95, 0.35, 0.9}});  // a box in front
  return boxes;
}

// A frame from a stop near the planned one: a few cm and a degree or two off.
cbostm::Frame frame_of(const std::string& state, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> cm(0.0, 0.02);
  std::normal_distribution<double> yaw(0.0, 0.02);
  const Eigen::Vector3d eye(0.8 + cm(rng), 0.1 + cm(rng), 1.0);
  const Eigen::Vector3d target(3.0, 0.1 + 2.2 * yaw(rng), 0.8);
  return cbostm::test::render_boxes(scene(state), cbostm::test::look_at(eye, target), {}, seed);
}

class Classifier : public ::testing::Test {
 protected:
  void SetUp() override {
    site_ = cbostm::load_site(dir_.write("site.yaml", kSite));
    for (const std::string label : {"present", "missing"})
      for (std::uint64_t i = 0; i < 6; ++i) {
        const auto f = frame_of(label, 100 + i + (label == "missing" ? 50 : 0));
        templates_.push_back(cbostm::record_template(f, f.W_T_S, site_.objects[0], label, "r1", "2026-12-12T00:00:00Z"));
      }
    for (const auto& t : templates_) pointers_.push_back(&t);
  }
  cbostm::Classification classify(const cbostm::Frame& f, double threshold) {
    const auto occ = cbostm::count_area_occupancy(f.points, f.W_T_S, site_.objects[0].area, site_.objects[0].grid);
    return cbostm::classify_signature(cbostm::signature_from_counts(occ.counts, 1), occ.points_in_area, site_.objects[0],
                                      pointers_, threshold);
  }
  TempDir dir_;
  cbostm::Site site_;
  std::vector<cbostm::Template> templates_;
  std::vector<const cbostm::Template*> pointers_;
};

TEST_F(Classifier, RecognisesKnownStatesFromNewStops) {
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    for (const std::string label : {"present", "missing"}) {
      const auto c = classify(frame_of(label, 1000 + seed), 0.0);
      EXPECT_EQ(c.label, label) << "seed " << seed << " score " << c.score << " runner-up " << c.runner_up;
      EXPECT_FALSE(c.rejected);
      EXPECT_GT(c.score, c.runner_up_score);
      EXPECT_EQ(c.runner_up, label == "present" ? "missing" : "present");
      EXPECT_GT(c.points, 1000U);
    }
  }
}

TEST_F(Classifier, AutoThresholdRejectsAnObstructionButNotTheKnownStates) {
  const auto threshold = cbostm::auto_reject_threshold(site_.objects[0], pointers_);
  ASSERT_TRUE(threshold.has_value());
  EXPECT_GT(*threshold, 0.5);
  EXPECT_LT(*threshold, 1.0);
  int obstructed = 0, known_rejected = 0;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    obstructed += classify(frame_of("obstructed", 2000 + seed), *threshold).label == "obstructed";
    known_rejected += classify(frame_of("present", 3000 + seed), *threshold).rejected;
    known_rejected += classify(frame_of("missing", 4000 + seed), *threshold).rejected;
  }
  EXPECT_GE(obstructed, 7);
  EXPECT_LE(known_rejected, 1);
}

TEST_F(Classifier, ATemplateRecordedWithABoxInTheWayIsNamedAsSettingTheThreshold) {
  EXPECT_FALSE(cbostm::auto_threshold_outlier(site_.objects[0], pointers_).has_value());
  // One more `present` template, recorded while a box stood in front of the extinguisher.
  auto with_box = pointers_;
  const auto f = frame_of("obstructed", 77);
  cbostm::Template bad = cbostm::record_template(f, f.W_T_S, site_.objects[0], "present", "r1", "2026-12-12T00:00:00Z");
  bad.file = "templates/ext_1/present__boxed.yaml";
  with_box.push_back(&bad);
  const auto warning = cbostm::auto_threshold_outlier(site_.objects[0], with_box);
  ASSERT_TRUE(warning.has_value());
  EXPECT_NE(warning->find("present__boxed.yaml"), std::string::npos) << *warning;
  EXPECT_NE(warning->find("re-record it"), std::string::npos) << *warning;
  // ... because it drags the threshold down, towards what an obstruction scores.
  EXPECT_LT(*cbostm::auto_reject_threshold(site_.objects[0], with_box),
            *cbostm::auto_reject_threshold(site_.objects[0], pointers_) - 0.02);
  const cbostm::ObjectMatcher m(site_.objects[0], with_box);
  EXPECT_EQ(m.threshold_outlier(), warning);
}

// The shift search scores a frame at its best placement; templates that carry their shifted reads
// are matched among themselves the same way, so the auto threshold sits under what such frames
// score, not under unshifted template-to-template scores, which localisation error spreads.
TEST_F(Classifier, ShiftedReadsPutTheAutoThresholdUnderWhatShiftedFramesScore) {
  const cbostm::ObjectSpec& o = site_.objects[0];
  ASSERT_TRUE(o.shift_search);
  // The robot believes itself a few cm off where it is (cells are 8.6 x 12 x 12 cm).
  std::mt19937_64 rng(42);
  std::normal_distribution<double> off(0.0, 0.035);
  auto badly_localised = [&](cbostm::Frame f) {
    f.W_T_S = Eigen::Translation3d(off(rng), off(rng), 0.0) * f.W_T_S;
    return f;
  };
  std::vector<cbostm::Template> ts;
  for (const std::string label : {"present", "missing"})
    for (std::uint64_t i = 0; i < 8; ++i) {
      const auto f = badly_localised(frame_of(label, 700 + i + (label == "missing" ? 50 : 0)));
      ts.push_back(cbostm::record_template(f, f.W_T_S, o, label, "r1", "2026-12-12T00:00:00Z"));
    }
  for (const auto& t : ts) ASSERT_EQ(t.shifted.size(), cbostm::search_shifts().size() - 1);
  std::vector<cbostm::Template> unshifted = ts;
  std::vector<const cbostm::Template*> p, q;
  for (auto& t : ts) p.push_back(&t);
  for (auto& t : unshifted) {
    t.shifted.clear();
    q.push_back(&t);
  }
  const cbostm::ObjectMatcher shifted(o, p);
  const cbostm::ObjectMatcher plain(o, q);
  int known_rejected = 0, known_rejected_plain = 0, obstructed = 0, obstructed_plain = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    for (const std::string label : {"present", "missing"}) {
      const auto f = badly_localised(frame_of(label, 5000 + seed + (label == "missing" ? 100 : 0)));
      known_rejected += shifted.classify(f, f.W_T_S).rejected;
      known_rejected_plain += plain.classify(f, f.W_T_S).rejected;
    }
    const auto f = badly_localised(frame_of("obstructed", 6000 + seed));
    obstructed += shifted.classify(f, f.W_T_S).label == "obstructed";
    obstructed_plain += plain.classify(f, f.W_T_S).label == "obstructed";
  }
  // Measured: thresholds 0.839 against 0.613; no known state rejected either way; obstructed 10 of
  // 10 against 0 of 10.
  EXPECT_GT(shifted.thresholds()[0], plain.thresholds()[0] + 0.1);
  EXPECT_LE(known_rejected, 1);
  EXPECT_LE(known_rejected_plain, 1);
  EXPECT_GE(obstructed, 9);
  EXPECT_LE(obstructed_plain, 3);
}

TEST_F(Classifier, ScoresAreTheSeedsAgreementFraction) {
  const auto f = frame_of("present", 5);
  const auto c = classify(f, 0.0);
  double best = 0.0;
  for (const auto* t : pointers_)
    if (t->label == "present")
      best = std::max(best, static_cast<double>(cbostm::agreeing_bits(c.signature, t->bits)) / 350.0);
  EXPECT_DOUBLE_EQ(c.score, best);
  EXPECT_DOUBLE_EQ(cbostm::match_score(c.signature, c.signature, cbostm::Scoring::jaccard), 1.0);
}

TEST_F(Classifier, WithoutTemplatesItSaysSo) {
  const auto f = frame_of("present", 6);
  EXPECT_THROW((void)cbostm::classify_signature(cbostm::Signature(350), 0, site_.objects[0], {}, 0.0), cbostm::Error);
  EXPECT_FALSE(cbostm::auto_reject_threshold(site_.objects[0], {pointers_[0]}).has_value());
}

TEST_F(Classifier, SiteClassifierSkipsObjectsOutOfViewAndRereadsTheStore) {
  cbostm::TemplateStore store(dir_ / "templates");
  for (const auto& t : templates_) (void)store.add(t);
  cbostm::SiteClassifier sc(site_, store);
  ASSERT_FALSE(sc.thresholds("ext_1").empty());
  EXPECT_GT(sc.thresholds("ext_1").front(), 0.5);
  const auto looking_away = cbostm::test::render_boxes(scene("present"), cbostm::test::look_at({0.8, 0, 1}, {0.8, -3, 1}), {}, 9);
  EXPECT_TRUE(sc.classify(looking_away, looking_away.W_T_S).empty());
  const auto f = frame_of("present", 10);
  auto results = sc.classify(f, f.W_T_S);
  ASSERT_EQ(results.size(), 1U);
  EXPECT_EQ(results[0].label, "present");
  // A template recorded while running is picked up on the next refresh.
  (void)store.add(templates_[0]);
  sc.refresh();
  EXPECT_EQ(store.all().size(), templates_.size() + 1);
}

}  // namespace

namespace {

TEST_F(Classifier, AnAreaHiddenCloseToTheCameraIsStillReportedAndRejected) {
  cbostm::TemplateStore store(dir_ / "templates");
  for (const auto& t : templates_) (void)store.add(t);
  cbostm::SiteClassifier sc(site_, store);
  auto boxes = scene("present");
  boxes.push_back({{1.5, -1.0, 0.0}, {1.7, 1.5, 2.0}});  // someone standing right in front of the robot
  const auto f = cbostm::test::render_boxes(boxes, cbostm::test::look_at({0.8, 0.1, 1.0}, {3.0, 0.1, 0.8}), {}, 21);
  const auto occ = cbostm::count_area_occupancy(f.points, f.W_T_S, site_.objects[0].area, site_.objects[0].grid);
  EXPECT_LT(occ.points_in_area, 20U);
  const auto results = sc.classify(f, f.W_T_S);
  ASSERT_EQ(results.size(), 1U);
  EXPECT_EQ(results[0].label, "obstructed");
  EXPECT_TRUE(results[0].rejected);
}

TEST_F(Classifier, DiscriminativeWeightsFavourTheCellsThatTellLabelsApart) {
  const auto w = cbostm::learn_voxel_weights(site_.objects[0], pointers_);
  ASSERT_EQ(w.size(), 350U);
  // Cells equal in every template (wall, air) keep the floor; the extinguisher's cells weigh most.
  std::size_t floor_cells = 0, heavy = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    floor_cells += w[i] < 0.021F;
    heavy += w[i] > 0.2F;
    bool all_same = true;
    for (const auto* t : pointers_) all_same = all_same && t->bits.test(i) == pointers_[0]->bits.test(i);
    if (all_same) {
      EXPECT_NEAR(w[i], 0.02F, 1e-6F) << i;
    }
  }
  EXPECT_GT(floor_cells, 200U);
  EXPECT_GT(heavy, 3U);
  cbostm::ObjectSpec o = site_.objects[0];
  o.scoring = cbostm::Scoring::discriminative;
  const cbostm::ObjectMatcher m(o, pointers_);
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    for (const std::string label : {"present", "missing"}) {
      const auto f = frame_of(label, 7000 + seed + (label == "missing" ? 50 : 0));
      EXPECT_EQ(m.classify(f, f.W_T_S).label, label) << seed;
    }
  }
  EXPECT_EQ(m.classify(frame_of("obstructed", 7100), frame_of("obstructed", 7100).W_T_S).label, "obstructed");
}

}  // namespace
