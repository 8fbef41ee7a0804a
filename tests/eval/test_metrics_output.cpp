// metrics_json schema and the terminal tables.
#include "eval_test_util.hpp"

#include <cbostm/eval/metrics.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

namespace cbostm {
namespace {

using evaltest::add_confusion;
using ::testing::HasSubstr;

TEST(MetricsJson, ExactSchema) {
  // a->a, a->b, b->b: confusion [[1,1],[0,1]].
  const std::vector<Prediction> p = {{"", "", "m", "a", "a"}, {"", "", "m", "a", "b"}, {"", "", "m", "b", "b"}};
  EXPECT_EQ(metrics_json(compute_metrics(p)),
            "{\"models\":{\"m\":{\"labels\":[\"a\",\"b\"],\"confusion\":[[1,1],[0,1]],\"support\":3,"
            "\"accuracy\":0.6666666667,\"precision\":0.75,\"recall\":0.75,\"f1\":0.6666666667,"
            "\"per_label\":{"
            "\"a\":{\"accuracy\":0.6666666667,\"precision\":1,\"recall\":0.5,\"f1\":0.6666666667,\"support\":2},"
            "\"b\":{\"accuracy\":0.6666666667,\"precision\":0.5,\"recall\":1,\"f1\":0.6666666667,\"support\":1}}}},"
            "\"warnings\":[]}");
}

TEST(MetricsJson, EscapesNamesAndListsWarnings) {
  const std::vector<Prediction> p = {{"", "", "door \"A\"", "open\\90", "closed"}};
  const std::string json = metrics_json(compute_metrics(p));
  EXPECT_THAT(json, HasSubstr("{\"models\":{\"door \\\"A\\\"\":{\"labels\":[\"open\\\\90\",\"closed\"]"));
  EXPECT_THAT(json, HasSubstr("\"warnings\":[\"door \\\"A\\\": label open\\\\90: precision is 0/0"));
  EXPECT_EQ(json.back(), '}');
}

TEST(MetricsTables, LaidOutLikeTheThesis) {
  std::vector<Prediction> p;
  add_confusion(p, "window", {"open", "closed"}, {{17, 3}, {1, 19}});
  add_confusion(p, "extinguisher", {"present", "missing"}, {{20, 0}, {0, 20}});
  const std::string text = metrics_tables(compute_metrics(p));
  EXPECT_THAT(text, HasSubstr("Model window: confusion matrix (40 observations)\n\n"
                              "        Predicted\n"
                              "True    open  closed\n"
                              "--------------------\n"
                              "open      17       3\n"
                              "closed     1      19\n"));
  EXPECT_THAT(text, HasSubstr("Label   Accuracy (%)  Precision (%)  Recall (%)  F1 (%)  Support\n"
                              "----------------------------------------------------------------\n"
                              "open           90.00          94.44       85.00   89.47       20\n"
                              "closed         90.00          86.36       95.00   90.48       20\n"));
  EXPECT_THAT(text, HasSubstr("Results per model\n\n"
                              "Model         Accuracy (%)  Precision (%)  Recall (%)  F1 (%)  Support\n"
                              "----------------------------------------------------------------------\n"
                              "window               90.00          90.40       90.00   89.97       40\n"
                              "extinguisher        100.00         100.00      100.00  100.00       40\n"));
  // The window's model section comes before the extinguisher's (order of first appearance).
  EXPECT_LT(text.find("Model window:"), text.find("Model extinguisher:"));
}

TEST(MetricsTables, AlignsWideUtf8Labels) {
  const std::vector<Prediction> p = {{"", "", "porta", "aberta_ção", "fechada"}, {"", "", "porta", "fechada", "fechada"}};
  const std::string text = metrics_tables(compute_metrics(p));
  // Right-aligned columns end at the same terminal column on every row of the per-label table.
  std::istringstream in(text.substr(text.find("Label ")));
  std::string header, rule, row1, row2;
  std::getline(in, header);
  std::getline(in, rule);
  std::getline(in, row1);
  std::getline(in, row2);
  auto width = [](const std::string& s) {
    std::size_t n = 0;
    for (unsigned char c : s) n += (c & 0xC0) != 0x80;
    return n;
  };
  EXPECT_EQ(width(header), width(row1));
  EXPECT_EQ(width(row1), width(row2));
  EXPECT_EQ(width(rule), width(header));
}

}  // namespace
}  // namespace cbostm
