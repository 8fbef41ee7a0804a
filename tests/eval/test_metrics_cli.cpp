// The built `cboscan metrics` on a CSV: tables or JSON on stdout, warnings on stderr, exit 1 with
// the file named on a broken CSV.
#include "eval_test_util.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <sys/wait.h>

namespace cbostm {
namespace {

using evaltest::ScratchDir;
using evaltest::slurp;
using ::testing::HasSubstr;

struct CliResult {
  int status = -1;
  std::string out, err;
};

CliResult cboscan(const ScratchDir& dir, const std::string& args) {
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd =
      std::string("'") + CBOSTM_CBOSCAN + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int raw = std::system(cmd.c_str());
  CliResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

const char* kCsv =
    "file,object,model,truth,predicted,score\n"
    "a.pcd,win_1,window,open,open,0.9\n"
    "b.pcd,win_1,window,open,closed,0.7\n"
    "c.pcd,win_1,window,closed,closed,0.8\n"
    "d.pcd,door_1,door,closed,closed,0.95\n";

TEST(MetricsCli, PrintsTables) {
  ScratchDir dir;
  const auto csv = dir.write("preds.csv", kCsv);
  const CliResult r = cboscan(dir, "metrics '" + csv.string() + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Model window: confusion matrix (3 observations)"));
  EXPECT_THAT(r.out, HasSubstr("open           66.67         100.00       50.00   66.67        2\n"));
  EXPECT_THAT(r.out, HasSubstr("Model door: confusion matrix (1 observation)"));
  EXPECT_THAT(r.out, HasSubstr("Results per model"));
  EXPECT_EQ(r.err, "");
}

TEST(MetricsCli, PrintsJsonAndWarnsOnStderr) {
  ScratchDir dir;
  const auto csv = dir.write("preds.csv", std::string(kCsv) + "e.pcd,door_1,door,closed,open_90,0.4\n");
  const CliResult r = cboscan(dir, "metrics --json '" + csv.string() + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"models\":{\"window\":{\"labels\":[\"open\",\"closed\"]", 0), 0U) << r.out;
  EXPECT_EQ(r.out.back(), '\n');
  EXPECT_THAT(r.err, HasSubstr("cboscan: warning: door: label open_90: recall is 0/0 (no true examples), reported as 0"));
}

TEST(MetricsCli, SiteGivesLabelOrder) {
  ScratchDir dir;
  const auto site = dir.write("site.yaml",
                              "objects:\n"
                              "  - id: door_101\n"
                              "    model: door\n"
                              "    area: { center: [4.0, 2.0, 1.05], size: [1.3, 1.3, 2.1] }\n"
                              "    grid: [7, 5, 10]\n"
                              "    labels: [closed, open_45, open_90]\n");
  const auto csv = dir.write("preds.csv", "model,truth,predicted\ndoor,open_90,open_90\ndoor,closed,unknown\n");
  const CliResult r = cboscan(dir, "metrics --json --site '" + site.string() + "' '" + csv.string() + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"models\":{\"door\":{\"labels\":[\"closed\",\"open_45\",\"open_90\",\"unknown\"]", 0), 0U)
      << r.out;
  EXPECT_THAT(r.err, HasSubstr("door: label open_45: never occurs"));
}

TEST(MetricsCli, BrokenCsvExitsOneNamingTheFile) {
  ScratchDir dir;
  const auto csv = dir.write("broken.csv", "model,truth,predicted\nwindow,open,open\nwindow,open\n");
  const CliResult r = cboscan(dir, "metrics '" + csv.string() + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "cboscan: error: " + csv.string() + ": line 3: expected 3 fields, found 2\n");
  EXPECT_EQ(r.out, "");
  const CliResult missing = cboscan(dir, "metrics '" + (dir / "nope.csv").string() + "'");
  EXPECT_EQ(missing.status, 1);
  EXPECT_THAT(missing.err, HasSubstr("nope.csv"));
}

TEST(MetricsCli, HelpDescribesTheCommand) {
  ScratchDir dir;
  const CliResult r = cboscan(dir, "metrics --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_THAT(r.out, HasSubstr("model, truth and predicted"));
  EXPECT_THAT(r.out, HasSubstr("--json"));
  EXPECT_THAT(r.out, HasSubstr("--site"));
}

}  // namespace
}  // namespace cbostm
