// A predictions CSV with thousands of distinct labels: refused at the line where a model passes
// kMaxLabelsPerModel, before any quadratic confusion matrix is allocated; --max-labels allows more.
#include "eval_test_util.hpp"
#include "run_command.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/eval/metrics.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

namespace cbostm {
namespace {

using evaltest::ScratchDir;

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// One row per label: every row brings a new distinct label to model "door".
std::filesystem::path many_labels(const ScratchDir& dir, std::size_t labels) {
  const auto p = dir.path() / "many.csv";
  std::ofstream out(p);
  out << "model,truth,predicted\n";
  for (std::size_t i = 0; i < labels; ++i) out << "door,l" << i << ",l" << i << "\n";
  return p;
}

TEST(MetricsLabelLimit, TheReaderNamesTheFileAndTheLine) {
  ScratchDir dir;
  const auto csv = many_labels(dir, 20000);
  try {
    (void)read_predictions_csv(csv);
    FAIL() << "20,000 labels read";
  } catch (const Error& e) {
    // Header on line 1; the 257th label on line 258.
    EXPECT_TRUE(has(e.what(), csv.string() + ": line 258: model 'door' has more than 256 distinct labels")) << e.what();
  }
  EXPECT_EQ(read_predictions_csv(csv, 20000).size(), 20000u);
}

TEST(MetricsLabelLimit, ComputeRefusesBeforeAllocating) {
  std::vector<Prediction> p(300);
  // Labels "0".."299" (not "l" + std::to_string(i): GCC 12 warns falsely about it, -Wrestrict).
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = {std::to_string(i), "o", "door", std::to_string(i), "x"};
  EXPECT_THROW((void)compute_metrics(p), Error);
  EXPECT_EQ(compute_metrics(p, {}, 400).models.at(0).labels.size(), 301u);
}

TEST(MetricsLabelLimit, TheCommandSaysSoQuicklyAndTheOptionAllowsMore) {
  ScratchDir dir;
  const auto csv = many_labels(dir, 20000);
  const std::string cboscan = CBOSTM_CBOSCAN;
  const auto t0 = std::chrono::steady_clock::now();
  auto r = test::run_command(cboscan + " metrics " + csv.string());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(has(r.err, "many.csv: line 258: model 'door' has more than 256 distinct labels")) << r.err;
  EXPECT_TRUE(has(r.err, "--max-labels")) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = test::run_command(cboscan + " metrics --json --max-labels 300 " + many_labels(dir, 300).string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace cbostm
