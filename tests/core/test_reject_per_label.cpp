// `reject_below` per label: a best match of a listed label is judged against that label's own
// threshold. A closed window is one tight shape; an open one is either sash at any angle, more set-ups
// than anyone records, so a frame unlike every closed template is open even when no open template
// is like it either.
#include <cbostm/match/classifier.hpp>
#include <cbostm/eval/dataset.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/match/site.hpp>

#include <gtest/gtest.h>

#include "temp_dir.hpp"
#include "template_fixtures.hpp"

#include <initializer_list>

namespace {

cbostm::ObjectSpec window_like() {
  cbostm::ObjectSpec o;
  o.id = "window";
  o.model = "window";
  o.grid = {7, 5, 10};
  o.labels = {"open", "closed"};
  o.on_reject = "open";
  o.scoring = cbostm::Scoring::agreement;
  return o;
}

cbostm::Template with_bits(const std::string& label, std::initializer_list<std::size_t> set) {
  return cbostm::test::template_with_bits("window", label, set);
}

cbostm::Signature bits(std::initializer_list<std::size_t> set) {
  cbostm::Signature s(350);
  for (std::size_t i : set) s.set(i);
  return s;
}

TEST(RejectPerLabel, OnlyTheListedLabelIsJudgedAgainstItsOwnThreshold) {
  cbostm::ObjectSpec o = window_like();
  o.reject_below.per_label.push_back({"closed", cbostm::RejectRule::Kind::fixed, 0.99});
  const std::vector<cbostm::Template> ts = {with_bits("closed", {0, 1, 2, 3}), with_bits("open", {100, 101, 102, 103})};
  const cbostm::ObjectMatcher m(o, {&ts[0], &ts[1]});
  ASSERT_EQ(m.thresholds(), (cbostm::LabelThresholds{0.0, 0.99}));

  const auto closed = m.classify(bits({0, 1, 2, 3}), 100);
  EXPECT_EQ(closed.label, "closed");
  EXPECT_FALSE(closed.rejected);
  // Four cells off the closed template (score 346/350 < 0.99), nearer it than the open one: open.
  const auto ajar = m.classify(bits({0, 1, 2, 3, 10, 11, 12, 13}), 100);
  EXPECT_EQ(ajar.best_match, "closed");
  EXPECT_TRUE(ajar.rejected);
  EXPECT_EQ(ajar.label, "open");
  EXPECT_DOUBLE_EQ(ajar.threshold, 0.99);
  // The open label is not listed: however far from its template, never rejected.
  const auto wide = m.classify(bits({100, 101, 102, 103, 200, 201, 202, 203, 204, 205}), 100);
  EXPECT_EQ(wide.best_match, "open");
  EXPECT_FALSE(wide.rejected);
  EXPECT_DOUBLE_EQ(wide.threshold, 0.0);
}

TEST(RejectPerLabel, AutoComesFromTheLabelsOwnTemplates) {
  cbostm::ObjectSpec o = window_like();
  // Closed templates agree to a cell; the open ones are far apart, which an object-wide threshold
  // would take as the spread to allow.
  const std::vector<cbostm::Template> ts = {with_bits("closed", {0, 1, 2}), with_bits("closed", {0, 1, 2, 3}),
                                            with_bits("closed", {0, 1, 2, 4}), with_bits("open", {100, 101, 102}),
                                            with_bits("open", {200, 201, 202, 203, 204, 205, 206, 207, 208, 209})};
  const auto p = cbostm::test::pointers(ts);
  o.reject_below.kind = cbostm::RejectRule::Kind::automatic;
  const double object_wide = cbostm::ObjectMatcher(o, p).thresholds()[1];
  o.reject_below.kind = cbostm::RejectRule::Kind::never;
  o.reject_below.per_label.push_back({"closed", cbostm::RejectRule::Kind::automatic, 0.0});
  const cbostm::ObjectMatcher m(o, p);
  EXPECT_GT(m.thresholds()[1], object_wide);
  EXPECT_DOUBLE_EQ(m.thresholds()[0], 0.0);
  EXPECT_FALSE(m.auto_threshold_unavailable());
  // A closed label with a single template has no leave-one-out: nothing of it is rejected, and it says so.
  const cbostm::ObjectMatcher lone(o, {&ts[0], &ts[3], &ts[4]});
  EXPECT_TRUE(lone.auto_threshold_unavailable());
  EXPECT_DOUBLE_EQ(lone.thresholds()[1], 0.0);
  EXPECT_FALSE(m.threshold_outlier().has_value());

  // One closed template recorded with something in the way: named, as the object-wide rule names it.
  std::vector<cbostm::Template> with_box = ts;
  for (std::size_t i = 0; i < 3; ++i) with_box.push_back(with_bits("closed", {0, 1, 2, 5}));
  cbostm::Template box = with_bits("closed", {0, 1, 2});
  for (std::size_t i = 300; i < 325; ++i) box.bits.set(i);  // 25 cells of something in front
  with_box.push_back(box);
  with_box.back().file = "templates/window/closed__boxed.yaml";
  const cbostm::ObjectMatcher boxed(o, cbostm::test::pointers(with_box));
  ASSERT_TRUE(boxed.threshold_outlier().has_value());
  EXPECT_NE(boxed.threshold_outlier()->find("closed__boxed.yaml"), std::string::npos) << *boxed.threshold_outlier();
  EXPECT_LT(boxed.thresholds()[1], m.thresholds()[1]);
}

cbostm::ObjectSpec extinguisher_like() {
  cbostm::ObjectSpec o;
  o.id = "ext";
  o.model = "extinguisher";
  o.grid = {7, 5, 10};
  o.labels = {"present", "missing", "obstructed"};
  o.on_reject = "obstructed";
  o.scoring = cbostm::Scoring::agreement;
  return o;
}

cbostm::Signature cells(std::size_t first, std::size_t count) {
  cbostm::Signature s(350);
  for (std::size_t i = first; i < first + count; ++i) s.set(i);
  return s;
}

cbostm::Template ext_template(const std::string& label, const cbostm::Signature& bits) {
  cbostm::Template t = cbostm::test::template_with_bits("ext", label, {});
  t.bits = bits;
  return t;
}

// The empty bracket is one shape (its templates alike to the cell); the extinguisher spreads over
// the robots' localisation. `{ missing: auto, others: auto }` holds a best match of `missing` to
// the bracket's own threshold and `present` to the object-wide one.
TEST(RejectPerLabel, OthersTakeTheObjectWideThresholdAndTheTightLabelItsOwn) {
  cbostm::ObjectSpec o = extinguisher_like();
  std::vector<cbostm::Template> ts;
  for (int i = 0; i < 5; ++i) ts.push_back(ext_template("missing", cells(0, 40)));  // the bare wall
  // The extinguisher seen 0-20 cells aside: its templates match each other 10 cells off at worst.
  for (std::size_t shift : {0U, 5U, 10U, 15U, 20U}) ts.push_back(ext_template("present", cells(100 + shift, 60)));
  const auto p = cbostm::test::pointers(ts);
  o.reject_below.kind = cbostm::RejectRule::Kind::automatic;
  const cbostm::ObjectMatcher object_wide(o, p);
  o.reject_below.per_label.push_back({"missing", cbostm::RejectRule::Kind::automatic, 0.0});
  const cbostm::ObjectMatcher m(o, p);
  const double wide = object_wide.thresholds()[0];
  EXPECT_DOUBLE_EQ(m.thresholds()[0], wide);  // present: the object-wide threshold
  EXPECT_DOUBLE_EQ(m.thresholds()[2], wide);  // as is every other label not listed
  // missing: identical templates, so the median less four times the two cells' spread allowed.
  EXPECT_NEAR(m.thresholds()[1], 1.0 - 8.0 / 350.0, 1e-9);
  EXPECT_GT(m.thresholds()[1], wide + 0.02);

  // The wall with something in front of it, 12 cells unlike the bare wall: object-wide that is
  // within what the extinguisher's spread allows, and read missing; held to the wall's own
  // threshold it is obstructed.
  cbostm::Signature blocked = cells(0, 40);
  for (std::size_t i = 200; i < 212; ++i) blocked.set(i);
  EXPECT_EQ(object_wide.classify(blocked, 100).label, "missing");
  const auto c = m.classify(blocked, 100);
  EXPECT_EQ(c.best_match, "missing");
  EXPECT_EQ(c.label, "obstructed");
  // A bare wall with five cells of sensor noise is still missing: the two cells' spread leaves
  // room for it (one cell's would put the threshold at 4 cells).
  cbostm::Signature noisy = cells(0, 40);
  for (std::size_t i = 300; i < 305; ++i) noisy.set(i);
  EXPECT_EQ(m.classify(noisy, 100).label, "missing");
  // The extinguisher 8 cells from its nearest template: present, as object-wide.
  cbostm::Signature aside = cells(103, 60);
  for (std::size_t i = 300; i < 304; ++i) aside.set(i);
  EXPECT_EQ(m.classify(aside, 100).label, "present");
}

// Rendered 640x480 frames of the simulated window (seed 1): the train split opens a sash 60-90 deg
// only, the test split from 25 deg, so the sash open 25-60 deg is like no template.
TEST(RejectPerLabel, RenderedWindowOpenLikeNoTemplateIsReadOpen) {
  const cbostm::test::TempDir dir;
  const auto out = dir.path() / "w";
  cbostm::test::write_window_dataset(out, 1, 10, 10);
  const cbostm::Site site = cbostm::load_site(out / "site.yaml");
  const cbostm::ObjectSpec& window = site.object("window_201");
  ASSERT_EQ(window.reject_below.per_label.size(), 1U);  // what synth writes: { closed: auto }, on_reject: open
  EXPECT_EQ(window.on_reject, "open");
  const std::vector<cbostm::Template> ts = cbostm::test::record_split(out, site, window);
  const auto p = cbostm::test::pointers(ts);
  const cbostm::ObjectMatcher per_label(window, p);
  cbostm::ObjectSpec never = window;
  never.reject_below = {};
  const cbostm::ObjectMatcher best_match(never, p);
  int open_right = 0, open_right_before = 0, closed_right = 0, closed = 0, open = 0;
  for (const auto& f : cbostm::list_split(out, "test", site)) {
    const cbostm::Frame frame = cbostm::read_frame(f.file);
    const std::string label = per_label.classify(frame, frame.W_T_S).label;
    if (f.label == "closed") {
      ++closed;
      closed_right += label == "closed";
    } else {
      ++open;
      open_right += label == "open";
      open_right_before += best_match.classify(frame, frame.W_T_S).label == "open";
    }
  }
  ASSERT_EQ(closed, 10);
  ASSERT_EQ(open, 10);
  EXPECT_GT(open_right, open_right_before);  // measured: 10 against 5
  EXPECT_GE(closed_right, 9);                // measured: 10
}

}  // namespace
