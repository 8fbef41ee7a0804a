// `score: auto`: the leave-one-out choice between the scores, on signatures built to tell them
// apart and on rendered windows, whose open sashes (glass gives no return) differ from the closed
// window in a few cells of many empty ones.
#include <cbostm/match/classifier.hpp>
#include <cbostm/eval/dataset.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/match/recorder.hpp>
#include "match/scoring_choice.hpp"
#include <cbostm/match/site.hpp>

#include <gtest/gtest.h>

#include "temp_dir.hpp"
#include "template_fixtures.hpp"

#include <filesystem>
#include <initializer_list>

namespace {

cbostm::ObjectSpec object_with(std::initializer_list<std::string> labels) {
  cbostm::ObjectSpec o;
  o.id = "thing";
  o.model = "thing";
  o.grid = {7, 5, 10};
  o.labels = labels;
  return o;
}

cbostm::Template with_bits(const std::string& label, std::initializer_list<std::size_t> set) {
  return cbostm::test::template_with_bits("thing", label, set);
}

using cbostm::test::pointers;

TEST(ScoringChoice, MarginGrowsWithTheTemplates) {
  EXPECT_EQ(cbostm::scoring_switch_margin(4), 2U);
  EXPECT_EQ(cbostm::scoring_switch_margin(40), 2U);
  EXPECT_EQ(cbostm::scoring_switch_margin(50), 3U);
  EXPECT_EQ(cbostm::scoring_switch_margin(200), 10U);
}

TEST(ScoringChoice, JaccardWhenTheEmptyCellsMisleadTheAgreement) {
  // A "wall" of 20 cells in every template; each `open` template adds 12 cells that half overlap
  // another open template's. Against the agreement score an open template is nearer the closed
  // ones (12 cells off) than the other open ones (14 off); Jaccard, blind to the empty cells, puts
  // it with the open ones.
  const cbostm::ObjectSpec o = object_with({"open", "closed"});
  std::vector<cbostm::Template> ts;
  auto wall_plus = [](std::size_t from, std::size_t n) {
    std::vector<std::size_t> v;
    for (std::size_t i = 0; i < 20; ++i) v.push_back(i);
    for (std::size_t i = 0; i < n; ++i) v.push_back(from + i);
    return v;
  };
  for (int k = 0; k < 3; ++k) {
    cbostm::Template t = with_bits("closed", {});
    for (std::size_t i : wall_plus(300 + static_cast<std::size_t>(k), k ? 1 : 0)) t.bits.set(i);
    ts.push_back(t);
  }
  for (std::size_t k = 0; k < 4; ++k) {
    cbostm::Template t = with_bits("open", {});
    for (std::size_t i : wall_plus(100 + 7 * k, 12)) t.bits.set(i);
    ts.push_back(t);
  }
  const cbostm::ScoringChoice c = cbostm::choose_scoring(o, pointers(ts));
  EXPECT_EQ(c.templates, 7U);
  EXPECT_EQ(c.scoring, cbostm::Scoring::jaccard) << c.summary();
  EXPECT_GE(c.right[1], c.right[0] + 2) << c.summary();
  EXPECT_NE(c.summary().find("jaccard"), std::string::npos);
}

TEST(ScoringChoice, AgreementStaysOnATieOrASingleLabel) {
  const cbostm::ObjectSpec o = object_with({"a", "b"});
  // Two well separated clusters: every score labels every template right.
  std::vector<cbostm::Template> ts = {with_bits("a", {1, 2, 3}), with_bits("a", {1, 2, 3, 4}),
                                      with_bits("b", {200, 201, 202}), with_bits("b", {200, 201, 203})};
  const cbostm::ScoringChoice tie = cbostm::choose_scoring(o, pointers(ts));
  EXPECT_EQ(tie.scoring, cbostm::Scoring::agreement);
  EXPECT_EQ(tie.right[0], 4U);
  ts.resize(2);
  const cbostm::ScoringChoice one = cbostm::choose_scoring(o, pointers(ts));
  EXPECT_EQ(one.scoring, cbostm::Scoring::agreement);
  EXPECT_EQ(one.templates, 0U);  // nothing to compare
}

TEST(ScoringChoice, MatcherResolvesAutoAndKeepsANamedScore) {
  cbostm::ObjectSpec o = object_with({"a", "b"});
  const std::vector<cbostm::Template> ts = {with_bits("a", {1, 2}), with_bits("a", {1, 2, 3}), with_bits("b", {9}),
                                            with_bits("b", {9, 10})};
  ASSERT_EQ(o.scoring, cbostm::Scoring::automatic);  // the default
  const cbostm::ObjectMatcher automatic(o, pointers(ts));
  ASSERT_TRUE(automatic.scoring_choice().has_value());
  EXPECT_NE(automatic.object().scoring, cbostm::Scoring::automatic);
  o.scoring = cbostm::Scoring::jaccard;
  const cbostm::ObjectMatcher named(o, pointers(ts));
  EXPECT_FALSE(named.scoring_choice().has_value());
  EXPECT_EQ(named.object().scoring, cbostm::Scoring::jaccard);
}

// Rendered 640x480 frames of the simulated window (seed 2: 10 training, 10 test frames per label).
TEST(ScoringChoice, RenderedWindowsGetTheScoreThatReadsThemBetter) {
  const cbostm::test::TempDir dir;
  const auto out = dir.path() / "w";
  cbostm::test::write_window_dataset(out, 2, 10, 10);
  const cbostm::Site site = cbostm::load_site(out / "site.yaml");
  // The score alone: without the closed label's own reject threshold the site gives it.
  cbostm::ObjectSpec window = site.object("window_201");
  window.reject_below = {};
  window.visibility = false;  // the seed's binary signatures, every cell counted
  const std::vector<cbostm::Template> ts = cbostm::test::record_split(out, site, window);
  const cbostm::ObjectMatcher chosen(window, pointers(ts));
  ASSERT_TRUE(chosen.scoring_choice().has_value());
  EXPECT_EQ(chosen.object().scoring, cbostm::Scoring::jaccard) << *chosen.scoring_choice();
  cbostm::ObjectSpec seed_score = window;
  seed_score.scoring = cbostm::Scoring::agreement;
  const cbostm::ObjectMatcher agreement(seed_score, pointers(ts));
  int right_auto = 0, right_agreement = 0, frames = 0;
  for (const auto& f : cbostm::list_split(out, "test", site)) {
    const cbostm::Frame frame = cbostm::read_frame(f.file);
    right_auto += chosen.classify(frame, frame.W_T_S).label == f.label;
    right_agreement += agreement.classify(frame, frame.W_T_S).label == f.label;
    ++frames;
  }
  EXPECT_EQ(frames, 20);
  EXPECT_GT(right_auto, right_agreement);  // measured: 18 against 15
}

}  // namespace
