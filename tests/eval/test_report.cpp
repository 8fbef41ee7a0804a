// write_report: report.md with the tables and pictures, SVGs that are well-formed and carry the
// labels, counts, axes and legend.
#include "eval_test_util.hpp"

#include <cbostm/eval/report.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>

namespace cbostm {
namespace {

using evaltest::add_confusion;
using evaltest::ScratchDir;
using evaltest::slurp;
using ::testing::HasSubstr;
using ::testing::Not;

// Every element closed in order; enough to catch a broken writer without an XML library.
bool well_formed(const std::string& xml, std::string& why) {
  std::vector<std::string> open;
  for (std::size_t pos = xml.find('<'); pos != std::string::npos; pos = xml.find('<', pos + 1)) {
    const std::size_t end = xml.find('>', pos);
    if (end == std::string::npos) return why = "unterminated tag", false;
    const std::string tag = xml.substr(pos + 1, end - pos - 1);
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    if (tag[0] == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return why = "unexpected </" + tag.substr(1) + ">", false;
      open.pop_back();
    } else if (tag.back() != '/') {
      open.push_back(tag.substr(0, tag.find_first_of(" \n")));
    }
  }
  if (!open.empty()) return why = "unclosed <" + open.back() + ">", false;
  // Bare ampersands must be entities.
  if (std::regex_search(xml, std::regex("&(?!(amp|lt|gt|quot|apos);)"))) return why = "bare &", false;
  return true;
}

MetricsReport sample() {
  std::vector<Prediction> p;
  add_confusion(p, "window", {"open", "closed"}, {{17, 3}, {1, 19}});
  add_confusion(p, "door", {"closed", "open_22.5", "open_45"}, {{20, 0, 0}, {0, 19, 1}, {0, 0, 20}});
  return compute_metrics(p, {{"door", {"closed", "open_22.5", "open_45", "open_90"}}});
}

TEST(Report, WritesMarkdownAndPictures) {
  ScratchDir dir;
  const auto out = dir / "report";
  const MetricsReport r = sample();
  write_report(out, r, {"Benchmark <CboTM>", "data/bench", "cboscan eval data/bench --out report", "2026-12-12T17:00:00Z"});

  // The per-label bars said no more than the per-label table: gone. Without scores, no score plots.
  for (const char* name : {"report.md", "summary.svg", "window_confusion.svg", "door_confusion.svg"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(out / name)) << name;
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(out), {}), 4) << "temporary files left behind";

  const std::string md = slurp(out / "report.md");
  EXPECT_EQ(md.rfind("# Benchmark \\<CboTM\\>\n", 0), 0U) << md.substr(0, 80);
  EXPECT_THAT(md, HasSubstr("| Dataset | data/bench |"));
  EXPECT_THAT(md, HasSubstr("| Command | `cboscan eval data/bench --out report` |"));
  EXPECT_THAT(md, HasSubstr("| Generated | 2026-12-12T17:00:00Z |"));
  EXPECT_THAT(md, HasSubstr("](summary.svg)"));
  EXPECT_THAT(md, HasSubstr("| Model | Accuracy (%) | Precision (%) | Recall (%) | F1 (%) | Support |\n"
                            "| :--- | ---: | ---: | ---: | ---: | ---: |\n"
                            "| window | 90.00 | 90.40 | 90.00 | 89.97 | 40 |\n"));
  EXPECT_THAT(md, HasSubstr("## Model window"));
  EXPECT_THAT(md, Not(HasSubstr("_metrics.svg")));
  EXPECT_THAT(md, Not(HasSubstr("## Frames read wrong")));  // no predictions given
  EXPECT_THAT(md, HasSubstr("](window_confusion.svg)"));
  EXPECT_THAT(md, HasSubstr("| True \\ Predicted | open | closed |\n| :--- | ---: | ---: |\n"
                            "| **open** | **17** | 3 |\n| **closed** | 1 | **19** |\n"));
  EXPECT_THAT(md, HasSubstr("| open | 90.00 | 94.44 | 85.00 | 89.47 | 20 |"));
  EXPECT_THAT(md, HasSubstr("| open_90 | 100.00 | 0.00 | 0.00 | 0.00 | 0 |"));
  EXPECT_THAT(md, HasSubstr("## Warnings\n\n- door: label open_90: never occurs (no true examples, never predicted): "
                            "precision, recall and F1 are 0/0, reported as 0\n"));
  EXPECT_LT(md.find("## Model window"), md.find("## Model door"));
}

TEST(Report, SvgsAreWellFormedAndComplete) {
  const MetricsReport r = sample();
  const ModelMetrics& window = r.models.at(0);
  std::string why;

  const std::string bars = metrics_bar_chart_svg(window);
  EXPECT_TRUE(well_formed(bars, why)) << why;
  EXPECT_EQ(bars.rfind("<?xml", 0), 0U);
  EXPECT_THAT(bars, HasSubstr("xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_THAT(bars, Not(HasSubstr("href")));  // self-contained
  for (const char* s : {">Accuracy<", ">Precision<", ">Recall<", ">F1<", ">Percent (axis from 80 %)<", ">Label<", ">open<",
                        ">closed<", ">94.4<", ">100<"}) {
    EXPECT_THAT(bars, HasSubstr(s));
  }

  const std::string heat = confusion_heatmap_svg(window);
  EXPECT_TRUE(well_formed(heat, why)) << why;
  for (const char* s : {">Predicted<", ">True<", ">17<", ">3<", ">1<", ">19<", ">85.0%<", "share of true row"}) {
    EXPECT_THAT(heat, HasSubstr(s));
  }
  // Cell colour follows the row share: the 17 of 20 cell is darker than the 3 of 20 one.
  std::smatch m;
  const std::regex cell("fill=\"#([0-9a-f]{6})\" stroke=\"#ffffff\"");
  std::vector<int> lightness;
  for (auto it = std::sregex_iterator(heat.begin(), heat.end(), cell); it != std::sregex_iterator(); ++it) {
    const int rgb = std::stoi((*it)[1].str(), nullptr, 16);
    lightness.push_back(((rgb >> 16) & 255) + ((rgb >> 8) & 255) + (rgb & 255));
  }
  ASSERT_EQ(lightness.size(), 4U);
  EXPECT_LT(lightness[0], lightness[1]);
  EXPECT_LT(lightness[3], lightness[2]);

  EXPECT_TRUE(well_formed(summary_bar_chart_svg(r), why)) << why;
}

TEST(Report, UnsafeModelNamesBecomeSafeFileNames) {
  ScratchDir dir;
  const std::vector<Prediction> p = {{"", "", "fire ext/<1>", "a&b", "a&b"}, {"", "", "fire_ext__1_", "x", "x"}};
  const MetricsReport r = compute_metrics(p);
  write_report(dir.path(), r, {"t", "d", "c", "now"});
  EXPECT_TRUE(std::filesystem::exists(dir / "fire_ext__1__confusion.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir / "fire_ext__1_-2_confusion.svg"));  // no clash
  std::string why;
  const std::string heat = slurp(dir / "fire_ext__1__confusion.svg");
  EXPECT_TRUE(well_formed(heat, why)) << why;
  EXPECT_THAT(heat, HasSubstr(">a&amp;b<"));
  EXPECT_THAT(slurp(dir / "report.md"), HasSubstr("## Model fire ext/\\<1\\>"));
}

TEST(Report, ListsTheFramesReadWrongWithTheirPicturesAndPlotsTheScores) {
  ScratchDir dir;
  std::vector<Prediction> p;
  for (int i = 0; i < 8; ++i) {
    Prediction right{"test/door/closed/" + std::to_string(i) + ".pcd", "door_1", "door", "closed", "closed", 0.95 - 0.01 * i};
    right.runner_up = "open";
    right.runner_up_score = 0.7;
    right.threshold = 0.8;
    p.push_back(right);
  }
  Prediction wrong{"test/door/open/9.pcd", "door_1", "door", "open", "closed", 0.83};
  wrong.runner_up = "open";
  wrong.runner_up_score = 0.81;
  wrong.threshold = 0.8;
  p.push_back(wrong);
  const MetricsReport r = compute_metrics(p, {{"door", {"closed", "open"}}});
  ReportDetails details{p, std::vector<std::string>(p.size())};
  details.pictures.back() = "misread/001_door_1.png";
  write_report(dir.path(), r, {"t", "d", "c", "now"}, details);
  const std::string md = slurp(dir / "report.md");
  EXPECT_THAT(md, HasSubstr("## Frames read wrong\n\n1 frame of 9."));
  EXPECT_THAT(md, HasSubstr("| `test/door/open/9.pcd` | door_1 | open | closed | 0.830 | open 0.810 | 0.020 | "
                            "[picture](misread/001_door_1.png) |"));
  EXPECT_THAT(md, HasSubstr("![test/door/open/9.pcd: open read as closed](misread/001_door_1.png)"));
  EXPECT_THAT(md, HasSubstr("](door_scores.svg)"));
  const std::string scores = slurp(dir / "door_scores.svg");
  std::string why;
  EXPECT_TRUE(well_formed(scores, why)) << why;
  std::size_t dots = 0;
  for (auto pos = scores.find("<circle"); pos != std::string::npos; pos = scores.find("<circle", pos + 1)) ++dots;
  EXPECT_EQ(dots, 9U);
  EXPECT_THAT(scores, HasSubstr("score (axis from 0.75)"));  // just below the lowest score or threshold, not at 0
  // The summary's percent axis starts below the lowest figure, not at 0.
  EXPECT_THAT(slurp(dir / "summary.svg"), HasSubstr("axis from"));
}

TEST(Report, EmptyReportStillWritesMarkdown) {
  ScratchDir dir;
  write_report(dir.path(), MetricsReport{}, {"t", "d", "c", "now"});
  EXPECT_THAT(slurp(dir / "report.md"), HasSubstr("No predictions were evaluated."));
}

}  // namespace
}  // namespace cbostm
