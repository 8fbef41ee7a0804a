// compute_metrics against confusion matrices worked out by hand, most of them the dissertation's
// own (chapter 5). Assertions are on the exact fractions; the thesis' printed percentages are
// checked to within its rounding (it truncates some figures, e.g. 94.44 printed as 94.4).
#include "eval_test_util.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/eval/metrics.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

namespace cbostm {
namespace {

using evaltest::add_confusion;
using ::testing::ElementsAre;

constexpr double kEps = 1e-12;

double f1(double p, double r) { return 2 * p * r / (p + r); }

const LabelMetrics& label(const ModelMetrics& m, const std::string& name) {
  auto it = std::find_if(m.per_label.begin(), m.per_label.end(), [&](const LabelMetrics& l) { return l.label == name; });
  if (it == m.per_label.end()) throw std::runtime_error("no label " + name);
  return *it;
}

// Thesis percentages are printed with at most two decimals and sometimes truncated.
void expect_thesis(double fraction, double printed_percent) { EXPECT_NEAR(100 * fraction, printed_percent, 0.05); }

TEST(Metrics, ThesisTable512aWindowGivesTables513aAnd516a) {
  std::vector<Prediction> p;
  add_confusion(p, "window", {"open", "closed"}, {{17, 3}, {1, 19}});
  const MetricsReport r = compute_metrics(p);
  ASSERT_EQ(r.models.size(), 1U);
  const ModelMetrics& m = r.models[0];
  EXPECT_THAT(m.labels, ElementsAre("open", "closed"));
  EXPECT_EQ(m.confusion, (std::vector<std::vector<std::size_t>>{{17, 3}, {1, 19}}));
  EXPECT_EQ(m.support, 40U);
  EXPECT_TRUE(r.warnings.empty());

  const LabelMetrics& open = label(m, "open");
  EXPECT_NEAR(open.accuracy, 36.0 / 40, kEps);
  EXPECT_NEAR(open.precision, 17.0 / 18, kEps);
  EXPECT_NEAR(open.recall, 17.0 / 20, kEps);
  EXPECT_NEAR(open.f1, f1(17.0 / 18, 0.85), kEps);
  EXPECT_EQ(open.support, 20U);
  const LabelMetrics& closed = label(m, "closed");
  EXPECT_NEAR(closed.accuracy, 0.9, kEps);
  EXPECT_NEAR(closed.precision, 19.0 / 22, kEps);
  EXPECT_NEAR(closed.recall, 0.95, kEps);
  EXPECT_NEAR(closed.f1, f1(19.0 / 22, 0.95), kEps);
  // The brief's figures: precision 94.44/86.36, recall 85/95, F1 89.47/90.48.
  EXPECT_NEAR(100 * open.precision, 94.44, 0.005);
  EXPECT_NEAR(100 * closed.precision, 86.36, 0.005);
  EXPECT_NEAR(100 * open.f1, 89.47, 0.005);
  EXPECT_NEAR(100 * closed.f1, 90.48, 0.005);
  // Table 5.13(a) prints 94,4 / 89,45 / 90,47: truncated, hence the looser check.
  expect_thesis(open.precision, 94.4);
  expect_thesis(open.f1, 89.45);
  expect_thesis(closed.f1, 90.47);

  EXPECT_NEAR(m.accuracy, 0.9, kEps);
  EXPECT_NEAR(m.precision, (17.0 / 18 + 19.0 / 22) / 2, kEps);
  EXPECT_NEAR(m.recall, 0.9, kEps);
  EXPECT_NEAR(m.f1, (f1(17.0 / 18, 0.85) + f1(19.0 / 22, 0.95)) / 2, kEps);
  // Table 5.16(a): 90,00 / 90,40 / 90,00 / 89,96 (exact F1 mean is 89.975).
  expect_thesis(m.accuracy, 90.00);
  expect_thesis(m.precision, 90.40);
  expect_thesis(m.recall, 90.00);
  expect_thesis(m.f1, 89.96);
}

TEST(Metrics, ThesisTable512cDoorGivesTables513cAnd516a) {
  const std::vector<std::string> labels = {"closed", "open_22.5", "open_45", "open_67.5", "open_90"};
  std::vector<Prediction> p;
  add_confusion(p, "door", labels,
                {{20, 0, 0, 0, 0}, {0, 19, 1, 0, 0}, {0, 0, 20, 0, 0}, {0, 0, 0, 20, 0}, {0, 0, 0, 0, 20}});
  const MetricsReport r = compute_metrics(p);
  ASSERT_EQ(r.models.size(), 1U);
  const ModelMetrics& m = r.models[0];
  EXPECT_EQ(m.labels, labels);
  EXPECT_TRUE(r.warnings.empty());

  for (const char* perfect : {"closed", "open_67.5", "open_90"}) {
    const LabelMetrics& l = label(m, perfect);
    EXPECT_DOUBLE_EQ(l.accuracy, 1.0) << perfect;
    EXPECT_DOUBLE_EQ(l.precision, 1.0) << perfect;
    EXPECT_DOUBLE_EQ(l.recall, 1.0) << perfect;
    EXPECT_DOUBLE_EQ(l.f1, 1.0) << perfect;
  }
  const LabelMetrics& o22 = label(m, "open_22.5");
  EXPECT_NEAR(o22.accuracy, 0.99, kEps);
  EXPECT_NEAR(o22.precision, 1.0, kEps);
  EXPECT_NEAR(o22.recall, 0.95, kEps);
  EXPECT_NEAR(o22.f1, f1(1.0, 0.95), kEps);
  const LabelMetrics& o45 = label(m, "open_45");
  EXPECT_NEAR(o45.accuracy, 0.99, kEps);
  EXPECT_NEAR(o45.precision, 20.0 / 21, kEps);
  EXPECT_NEAR(o45.recall, 1.0, kEps);
  EXPECT_NEAR(o45.f1, f1(20.0 / 21, 1.0), kEps);
  // Table 5.13(c): 99 / 100 / 95 / 97,4 and 99 / 95,24 / 100 / 97,6 (F1 printed with one decimal).
  expect_thesis(o22.f1, 97.4);
  expect_thesis(o45.precision, 95.24);
  EXPECT_NEAR(100 * o45.f1, 97.6, 0.05);

  EXPECT_NEAR(m.accuracy, 0.99, kEps);
  EXPECT_NEAR(m.precision, (4 + 20.0 / 21) / 5, kEps);
  EXPECT_NEAR(m.recall, (4 + 0.95) / 5, kEps);
  EXPECT_NEAR(m.f1, (3 + f1(1.0, 0.95) + f1(20.0 / 21, 1.0)) / 5, kEps);
  // Table 5.16(a): 99,00 / 99,05 / 99,00 / 99,00.
  expect_thesis(m.accuracy, 99.00);
  expect_thesis(m.precision, 99.05);
  expect_thesis(m.recall, 99.00);
  expect_thesis(m.f1, 99.00);
}

TEST(Metrics, ThesisTable58ExtinguisherAgainstTable510) {
  std::vector<Prediction> p;
  add_confusion(p, "extinguisher", {"present", "missing", "obstructed"},
                {{1438, 10, 4}, {6, 1156, 3}, {0, 0, 10}});
  const MetricsReport r = compute_metrics(p);
  const ModelMetrics& m = r.models.at(0);
  const double n = 2627;
  EXPECT_EQ(m.support, 2627U);

  const LabelMetrics& present = label(m, "present");  // TP 1438, FN 14, FP 6
  EXPECT_NEAR(present.accuracy, (n - 14 - 6) / n, kEps);
  EXPECT_NEAR(present.precision, 1438.0 / 1444, kEps);
  EXPECT_NEAR(present.recall, 1438.0 / 1452, kEps);
  EXPECT_NEAR(present.f1, f1(1438.0 / 1444, 1438.0 / 1452), kEps);
  EXPECT_EQ(present.support, 1452U);
  // This row of table 5.10 follows from table 5.8: 99,24 / 99,58 / 99,04 / 99,31.
  expect_thesis(present.accuracy, 99.24);
  expect_thesis(present.precision, 99.58);
  expect_thesis(present.recall, 99.04);
  expect_thesis(present.f1, 99.31);

  const LabelMetrics& missing = label(m, "missing");  // TP 1156, FN 9, FP 10
  EXPECT_NEAR(missing.accuracy, (n - 9 - 10) / n, kEps);
  EXPECT_NEAR(missing.precision, 1156.0 / 1166, kEps);
  EXPECT_NEAR(missing.recall, 1156.0 / 1165, kEps);
  expect_thesis(missing.recall, 99.23);

  const LabelMetrics& obstructed = label(m, "obstructed");  // TP 10, FN 0, FP 7
  EXPECT_NEAR(obstructed.accuracy, (n - 7) / n, kEps);
  EXPECT_NEAR(obstructed.precision, 10.0 / 17, kEps);
  EXPECT_NEAR(obstructed.recall, 1.0, kEps);
  EXPECT_NEAR(obstructed.f1, f1(10.0 / 17, 1.0), kEps);
  expect_thesis(obstructed.precision, 58.82);
  // Table 5.10 prints missing 99,16 / 98,89 / - / 99,06 and obstructed 99,62 / - / 76,92 / 66,67,
  // which no reading of table 5.8 gives (recall 76.92 would need 3 missed obstructions, the
  // matrix has none); the exact maths above stands.

  // Table 5.11's model accuracy (99,12) is correct/total of table 5.8.
  EXPECT_NEAR(m.accuracy, (1438 + 1156 + 10) / n, kEps);
  expect_thesis(m.accuracy, 99.12);
  EXPECT_NEAR(m.precision, (1438.0 / 1444 + 1156.0 / 1166 + 10.0 / 17) / 3, kEps);
  EXPECT_NEAR(m.recall, (1438.0 / 1452 + 1156.0 / 1165 + 1.0) / 3, kEps);
  expect_thesis(m.precision, 85.85);
  expect_thesis(m.recall, 99.42);
}

TEST(Metrics, ThesisPointNetDoorNeverPredictsOpen45AndWarns) {
  // Table 5.14(c): PointNet never predicts open_45, so its precision is 0/0.
  std::vector<Prediction> p;
  add_confusion(p, "door", {"closed", "open_22.5", "open_45", "open_67.5", "open_90"},
                {{20, 0, 0, 0, 0}, {0, 2, 0, 10, 8}, {0, 3, 0, 10, 7}, {0, 10, 0, 7, 3}, {16, 0, 0, 2, 2}});
  const MetricsReport r = compute_metrics(p);
  const ModelMetrics& m = r.models.at(0);
  const LabelMetrics& o45 = label(m, "open_45");
  EXPECT_EQ(o45.precision, 0.0);
  EXPECT_EQ(o45.recall, 0.0);
  EXPECT_EQ(o45.f1, 0.0);
  EXPECT_NEAR(o45.accuracy, 0.80, kEps);
  // F1 = 2TP / (2TP + FP + FN) = 0/20: a true zero, not a 0/0.
  EXPECT_THAT(r.warnings, ElementsAre("door: label open_45: precision is 0/0 (never predicted), reported as 0"));

  // Table 5.15(c), every row.
  const struct {
    const char* name;
    double acc, prec, rec, f1;
  } rows[] = {{"closed", 84.00, 55.56, 100.0, 71.4},
              {"open_22.5", 69.00, 13.33, 10.00, 11.4},
              {"open_45", 80.00, 0.00, 0.00, 0.00},
              {"open_67.5", 65.00, 24.14, 35.00, 28.57},
              {"open_90", 64.00, 10.00, 10.00, 10.00}};
  for (const auto& row : rows) {
    const LabelMetrics& l = label(m, row.name);
    expect_thesis(l.accuracy, row.acc);
    expect_thesis(l.precision, row.prec);
    expect_thesis(l.recall, row.rec);
    expect_thesis(l.f1, row.f1);
  }
  EXPECT_NEAR(label(m, "open_67.5").precision, 7.0 / 29, kEps);
  // Table 5.16(b): 31,00 / 20,61 / 31,00 / 24,29.
  EXPECT_NEAR(m.accuracy, 0.31, kEps);
  EXPECT_NEAR(m.precision, (20.0 / 36 + 2.0 / 15 + 0 + 7.0 / 29 + 0.1) / 5, kEps);
  expect_thesis(m.precision, 20.61);
  expect_thesis(m.recall, 31.00);
  expect_thesis(m.f1, 24.29);
}

TEST(Metrics, ThesisPointNetWindowTable514a) {
  std::vector<Prediction> p;
  add_confusion(p, "window", {"open", "closed"}, {{4, 16}, {0, 20}});
  const ModelMetrics m = compute_metrics(p).models.at(0);
  EXPECT_NEAR(label(m, "open").precision, 1.0, kEps);
  EXPECT_NEAR(label(m, "open").recall, 0.2, kEps);
  EXPECT_NEAR(label(m, "closed").precision, 20.0 / 36, kEps);
  EXPECT_NEAR(m.f1, (f1(1.0, 0.2) + f1(20.0 / 36, 1.0)) / 2, kEps);
  // Table 5.16(b): 60,00 / 77,78 / 60,00 / 52,38.
  expect_thesis(m.accuracy, 60.00);
  expect_thesis(m.precision, 77.78);
  expect_thesis(m.recall, 60.00);
  expect_thesis(m.f1, 52.38);
}

TEST(Metrics, PerLabelAccuracyIsOneVsRest) {
  // 3x3 by hand: [[2,1,0],[0,3,1],[1,0,2]], N = 10.
  std::vector<Prediction> p;
  add_confusion(p, "m", {"a", "b", "c"}, {{2, 1, 0}, {0, 3, 1}, {1, 0, 2}});
  const ModelMetrics m = compute_metrics(p).models.at(0);
  // a: TP 2, FN 1, FP 1, TN 6 -> 8/10; b: TP 3, FN 1, FP 1, TN 5 -> 8/10; c: TP 2, FN 1, FP 1 -> 8/10.
  EXPECT_NEAR(label(m, "a").accuracy, 0.8, kEps);
  EXPECT_NEAR(label(m, "b").precision, 0.75, kEps);
  EXPECT_NEAR(label(m, "b").recall, 0.75, kEps);
  EXPECT_NEAR(label(m, "c").precision, 2.0 / 3, kEps);
  EXPECT_NEAR(m.accuracy, 0.7, kEps);
  EXPECT_NEAR(m.precision, (2.0 / 3 + 0.75 + 2.0 / 3) / 3, kEps);
}

TEST(Metrics, SiteOrderFirstThenUnlistedInOrderOfAppearance) {
  std::vector<Prediction> p;
  add_confusion(p, "door", {"open_90", "closed"}, {{3, 0}, {1, 2}});
  p.push_back({"x.pcd", "door_1", "door", "closed", "unknown"});
  p.push_back({"y.pcd", "ext_1", "extinguisher", "present", "present"});
  const std::map<std::string, std::vector<std::string>> order = {
      {"door", {"closed", "open_22.5", "open_90", "closed"}},  // duplicate listed once
      {"window", {"open", "closed"}}};                          // a model with no predictions
  const MetricsReport r = compute_metrics(p, order);
  ASSERT_EQ(r.models.size(), 2U);
  EXPECT_EQ(r.models[0].model, "door");
  EXPECT_EQ(r.models[1].model, "extinguisher");
  const ModelMetrics& door = r.models[0];
  EXPECT_THAT(door.labels, ElementsAre("closed", "open_22.5", "open_90", "unknown"));
  EXPECT_EQ(door.confusion, (std::vector<std::vector<std::size_t>>{
                                {2, 0, 1, 1}, {0, 0, 0, 0}, {0, 0, 3, 0}, {0, 0, 0, 0}}));
  ASSERT_EQ(door.per_label.size(), 4U);
  EXPECT_EQ(door.per_label[1].label, "open_22.5");
  EXPECT_EQ(door.per_label[1].support, 0U);
  EXPECT_EQ(door.per_label[3].support, 0U);
  // Zero-support labels still count in the unweighted means (as 0).
  EXPECT_NEAR(door.recall, (2.0 / 4 + 0 + 1.0 + 0) / 4, kEps);
  EXPECT_THAT(r.warnings, ElementsAre("door: label open_22.5: never occurs (no true examples, never predicted): "
                                      "precision, recall and F1 are 0/0, reported as 0",
                                      "door: label unknown: recall is 0/0 (no true examples), reported as 0"));
  EXPECT_EQ(door.per_label[3].f1, 0.0);  // precision 0/1, recall 0/0
  EXPECT_THAT(r.models[1].labels, ElementsAre("present"));
}

TEST(Metrics, ModelsInOrderOfFirstAppearance) {
  std::vector<Prediction> p = {{"", "", "zeta", "a", "a"}, {"", "", "alpha", "b", "b"}, {"", "", "zeta", "b", "a"}};
  const MetricsReport r = compute_metrics(p);
  ASSERT_EQ(r.models.size(), 2U);
  EXPECT_EQ(r.models[0].model, "zeta");
  EXPECT_THAT(r.models[0].labels, ElementsAre("a", "b"));
  EXPECT_EQ(r.models[0].support, 2U);
  EXPECT_EQ(r.models[1].model, "alpha");
}

TEST(Metrics, EmptyInputGivesEmptyReport) {
  const MetricsReport r = compute_metrics({});
  EXPECT_TRUE(r.models.empty());
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Metrics, EmptyLabelIsAnError) {
  std::vector<Prediction> p = {{"a.pcd", "d", "door", "closed", "closed"}, {"b.pcd", "d", "door", "", "closed"}};
  try {
    (void)compute_metrics(p);
    FAIL() << "expected cbostm::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("prediction 2 (b.pcd): empty truth"));
  }
}

// Per robot: each robot's frames scored alone, robots in name order, models in the report's order;
// none with a single robot, and a label one robot never saw adds no warning.
TEST(Metrics, PerRobotFiguresScoreEachRobotsFramesAlone) {
  std::vector<Prediction> p;
  auto add = [&](const char* robot, const char* model, const char* truth, const char* predicted) {
    Prediction x;
    x.model = model;
    x.truth = truth;
    x.predicted = predicted;
    x.robot = robot;
    p.push_back(x);
  };
  add("r3", "door", "closed", "closed");
  add("r3", "door", "open_90", "closed");
  add("r2", "door", "closed", "closed");
  add("r2", "door", "open_90", "open_90");
  add("r2", "window", "open", "open");
  add("r3", "door", "closed", "closed");
  add("r3", "door", "open_90", "open_90");
  const MetricsReport r = compute_metrics(p);
  ASSERT_EQ(r.models.size(), 2u);
  EXPECT_NEAR(r.models[0].accuracy, 5.0 / 6.0, kEps);
  ASSERT_EQ(r.robots.size(), 2u);
  EXPECT_EQ(r.robots[0].robot, "r2");
  EXPECT_EQ(r.robots[1].robot, "r3");
  ASSERT_EQ(r.robots[0].models.size(), 2u);
  EXPECT_EQ(r.robots[0].models[0].model, "door");
  EXPECT_NEAR(r.robots[0].models[0].accuracy, 1.0, kEps);
  EXPECT_EQ(r.robots[0].models[1].model, "window");
  ASSERT_EQ(r.robots[1].models.size(), 1u);  // r3 saw no window
  EXPECT_NEAR(r.robots[1].models[0].accuracy, 0.75, kEps);
  EXPECT_EQ(r.robots[1].models[0].support, 4u);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();

  const std::string json = metrics_json(r);
  EXPECT_NE(json.find("\"robots\":{\"r2\":{\"door\":{\"support\":2,\"accuracy\":1"), std::string::npos) << json;
  const std::string text = metrics_tables(r);
  EXPECT_NE(text.find("Accuracy per robot"), std::string::npos) << text;
  EXPECT_NE(text.find("75.00 (4)"), std::string::npos) << text;
  EXPECT_NE(text.find("-"), std::string::npos);

  for (Prediction& x : p) x.robot = "r1";
  EXPECT_TRUE(compute_metrics(p).robots.empty());
  EXPECT_EQ(metrics_json(compute_metrics(p)).find("robots"), std::string::npos);
}

}  // namespace
}  // namespace cbostm
