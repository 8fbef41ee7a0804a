// predictions.csv: RFC 4180 quoting, any column order, tolerated CRLF/BOM/blank lines, and
// errors that name the file and the line.
#include "eval_test_util.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/eval/metrics.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace cbostm {
namespace {

using evaltest::ScratchDir;
using ::testing::HasSubstr;

std::string error_of(const std::filesystem::path& p) {
  try {
    (void)read_predictions_csv(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PredictionsCsv, RoundTripKeepsAwkwardFields) {
  ScratchDir dir;
  std::vector<Prediction> in = {
      {"frames/a,b.pcd", "door_1", "door", "open_22.5", "closed", 0.8125},
      {"say \"hi\".pcd", "obj", "window", "open", "open", std::numeric_limits<double>::quiet_NaN()},
      {"two\nlines.pcd", " padded ", "window", "closed", "open", 0.1},
      {"plain.pcd", "ext_1", "extinguisher", "present", "missing", 1.0 / 3.0},
  };
  const auto path = dir / "preds.csv";
  write_predictions_csv(path, in);
  const std::string text = evaltest::slurp(path);
  EXPECT_EQ(text.substr(0, text.find('\n')), "file,object,model,truth,predicted,score");
  EXPECT_THAT(text, HasSubstr("\"frames/a,b.pcd\",door_1,door,open_22.5,closed,0.8125\n"));
  EXPECT_THAT(text, HasSubstr("\"say \"\"hi\"\".pcd\",obj,window,open,open,\n"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1) << "temporary file left behind";

  const auto out = read_predictions_csv(path);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].file, in[i].file);
    EXPECT_EQ(out[i].object, in[i].object);
    EXPECT_EQ(out[i].model, in[i].model);
    EXPECT_EQ(out[i].truth, in[i].truth);
    EXPECT_EQ(out[i].predicted, in[i].predicted);
    if (std::isnan(in[i].score)) {
      EXPECT_TRUE(std::isnan(out[i].score));
    } else {
      EXPECT_EQ(out[i].score, in[i].score);  // shortest round-trip text: bit-exact
    }
  }
}

TEST(PredictionsCsv, AnyColumnOrderAndExtraColumns) {
  ScratchDir dir;
  const auto p = dir.write("p.csv", "predicted,robot,truth,model\nopen,r1,closed,window\nclosed,r2,closed,window\n");
  const auto out = read_predictions_csv(p);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].model, "window");
  EXPECT_EQ(out[0].truth, "closed");
  EXPECT_EQ(out[0].predicted, "open");
  EXPECT_EQ(out[0].file, "");
  EXPECT_TRUE(std::isnan(out[0].score));
}

TEST(PredictionsCsv, CrlfBomBlankLinesAndHeaderCase) {
  ScratchDir dir;
  const auto p = dir.write("p.csv", "\xEF\xBB\xBFModel, Truth ,PREDICTED,score\r\n"
                                    "door, closed ,\"open_90\",0.5\r\n"
                                    "\r\n"
                                    "door,open_90,open_90,\r\n"
                                    "\r\n\r\n");
  const auto out = read_predictions_csv(p);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].truth, "closed");  // unquoted fields are trimmed
  EXPECT_EQ(out[0].predicted, "open_90");
  EXPECT_EQ(out[0].score, 0.5);
  EXPECT_EQ(out[1].predicted, "open_90");
}

TEST(PredictionsCsv, QuotedFieldsMayHoldNewlinesAndLineNumbersStayPhysical) {
  ScratchDir dir;
  const auto p = dir.write("p.csv", "file,model,truth,predicted\n"
                                    "\"a\nb.pcd\",door,closed,closed\n"  // lines 2-3
                                    "c.pcd,door,closed\n");              // line 4
  EXPECT_EQ(error_of(p), p.string() + ": line 4: expected 4 fields, found 3");
}

TEST(PredictionsCsv, MissingColumnNamesTheColumn) {
  ScratchDir dir;
  const auto p = dir.write("preds.csv", "file,object,model,predicted,score\nx,y,door,open,0.5\n");
  EXPECT_EQ(error_of(p), p.string() + ": header: missing column 'truth'");
}

TEST(PredictionsCsv, ShortLineNamesFileAndLine) {
  ScratchDir dir;
  std::string text = "file,object,model,truth,predicted,score\n";
  for (int i = 0; i < 5; ++i) text += "f.pcd,door_1,door,closed,closed,0.9\n";
  text += "f.pcd,door_1,door,closed,closed\n";  // line 7
  const auto p = dir.write("preds.csv", text);
  EXPECT_EQ(error_of(p), p.string() + ": line 7: expected 6 fields, found 5");
}

TEST(PredictionsCsv, EmptyTruthOrPredictedIsAnError) {
  ScratchDir dir;
  const auto p = dir.write("p.csv", "model,truth,predicted\ndoor,closed,closed\ndoor,,closed\n");
  EXPECT_EQ(error_of(p), p.string() + ": line 3: empty 'truth'");
  const auto q = dir.write("q.csv", "model,truth,predicted\ndoor,closed,\"\"\n");
  EXPECT_EQ(error_of(q), q.string() + ": line 2: empty 'predicted'");
}

TEST(PredictionsCsv, OtherErrors) {
  ScratchDir dir;
  EXPECT_THAT(error_of(dir / "absent.csv"), HasSubstr((dir / "absent.csv").string() + ": cannot open"));
  const auto empty = dir.write("empty.csv", "\n\n");
  EXPECT_THAT(error_of(empty), HasSubstr(empty.string() + ": empty file"));
  const auto twice = dir.write("twice.csv", "model,truth,predicted,Model\n");
  EXPECT_EQ(error_of(twice), twice.string() + ": header: column 'model' appears twice");
  const auto score = dir.write("score.csv", "model,truth,predicted,score\ndoor,a,a,high\n");
  EXPECT_EQ(error_of(score), score.string() + ": line 2: score: 'high' is not a number");
  const auto open_quote = dir.write("quote.csv", "model,truth,predicted\ndoor,\"a,a\n");
  EXPECT_EQ(error_of(open_quote), open_quote.string() + ": line 2: quoted field is never closed");
  const auto after = dir.write("after.csv", "model,truth,predicted\ndoor,\"a\"x,a\n");
  EXPECT_EQ(error_of(after), after.string() + ": line 2: unexpected 'x' after a closing quote");
}

TEST(PredictionsCsv, HeaderOnlyGivesNoPredictions) {
  ScratchDir dir;
  EXPECT_TRUE(read_predictions_csv(dir.write("p.csv", "model,truth,predicted\n")).empty());
}

}  // namespace
}  // namespace cbostm
