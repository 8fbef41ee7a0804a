// End to end: `cboscan synth` writes references and hinges, `cboscan eval` estimates the poses of
// the test frames and reports their errors; wrong wiring or a wrong estimator breaks the bounds.
#include "pose_cli_util.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>
#include <vector>


namespace cbostm {
namespace {

using evaltest::number_after;
using evaltest::pose_error_of;
using evaltest::run;
using evaltest::ScratchDir;
using evaltest::slurp;
using ::testing::HasSubstr;

TEST(EvalPoseCli, SynthDoorAndBoxGetPoseErrors) {
  ScratchDir dir;
  const auto data = dir / "data", out = dir / "out", exact = dir / "exact";
  ASSERT_EQ(run("synth --out '" + data.string() + "' --scenes door,box --train 2 --test 4", dir), 0)
      << slurp(dir / "stderr.txt");
  EXPECT_TRUE(std::filesystem::exists(data / "references" / "door_101.pcd"));
  EXPECT_TRUE(std::filesystem::exists(data / "references" / "box_401.pcd"));
  EXPECT_THAT(slurp(data / "site.yaml"), HasSubstr("hinge: { point: [1.6, 4.16, 0], axis: [0, 0, 1], angles: { closed: 0, "
                                                      "open_22.5: 22.5, open_45: 45, open_67.5: 67.5, open_90: 90 } }"));

  // As cboscan sees the frames: from the pose the robot believes (3 cm / 1.5 deg localisation error).
  ASSERT_EQ(run("eval '" + data.string() + "' --jobs 2 --out '" + out.string() + "'", dir), 0)
      << slurp(dir / "stderr.txt");
  EXPECT_THAT(slurp(dir / "stdout.txt"), HasSubstr("Pose errors per model"));
  const std::string json = slurp(out / "metrics.json");
  const std::string door = pose_error_of(json, "door"), box = pose_error_of(json, "box");
  ASSERT_FALSE(door.empty()) << json;
  ASSERT_FALSE(box.empty()) << json;
  EXPECT_THAT(door, HasSubstr("\"frames\":40"));  // 2 doors x 5 labels x 4
  EXPECT_THAT(box, HasSubstr("\"frames\":4"));
  const double door_angle = number_after(door, "angle_deg", "median");
  ASSERT_TRUE(std::isfinite(door_angle)) << door;
  // Measured against the wall beside the leaf: 0.30 median, 1.18 p95 (3.9 median against the hinge alone).
  EXPECT_LT(door_angle, 1.5) << door;
  EXPECT_LT(number_after(door, "angle_deg", "p95"), 4.0) << door;
  EXPECT_TRUE(std::isfinite(number_after(box, "rotation_deg", "median"))) << box;
  // The site's hinge.angles let the measured opening pick the door's label (a door 6 deg ajar and
  // one 12 deg open fill the same 19 cm cells): 39 of 40 right, against 34 from the voxels alone.
  std::smatch accuracy;
  ASSERT_TRUE(std::regex_search(json, accuracy, std::regex("\"door\":\\{[^}]*?\"accuracy\":([0-9.]+)"))) << json;
  EXPECT_GE(std::stod(accuracy[1].str()), 0.9) << json;

  // With the true sensor pose of each frame the errors are the estimator's own.
  ASSERT_EQ(run("eval '" + data.string() + "' --jobs 2 --sensor-truth --out '" + exact.string() + "'", dir), 0)
      << slurp(dir / "stderr.txt");
  const std::string door_exact = pose_error_of(slurp(exact / "metrics.json"), "door");
  EXPECT_LT(number_after(door_exact, "angle_deg", "median"), 2.0) << door_exact;  // measured 0.15
  EXPECT_LT(number_after(door_exact, "angle_deg", "p95"), 5.0) << door_exact;     // measured 0.54

  // Per frame in predictions.csv, which `cboscan metrics` still reads.
  const std::string csv = slurp(out / "predictions.csv");
  EXPECT_THAT(csv, HasSubstr("score,robot,seen_share,hidden_share,pose,pose_reason,fitness,angle_deg,position_error_m,rotation_error_deg,"
                             "angle_error_deg\n"));
  EXPECT_THAT(slurp(out / "report.md"), HasSubstr("## Pose errors"));
  ASSERT_EQ(run("metrics '" + (out / "predictions.csv").string() + "'", dir), 0) << slurp(dir / "stderr.txt");
  EXPECT_THAT(slurp(dir / "stdout.txt"), HasSubstr("Model door: confusion matrix (40 observations)"));

  // The templates eval kept name the dataset's references, so a store gives the same pose errors.
  ASSERT_EQ(run("eval '" + data.string() + "' --jobs 2 --json --templates '" + (out / "templates").string() + "'", dir),
            0)
      << slurp(dir / "stderr.txt");
  EXPECT_EQ(pose_error_of(slurp(dir / "stdout.txt"), "door"), door);

  // The box's median needs more than 4 frames: about one in seven is fitted with two edges swapped.
  const auto boxes = dir / "boxes", box_out = dir / "box_out";
  ASSERT_EQ(run("synth --out '" + boxes.string() + "' --scenes box --train 2 --test 12", dir), 0)
      << slurp(dir / "stderr.txt");
  ASSERT_EQ(run("eval '" + boxes.string() + "' --jobs 2 --sensor-truth --out '" + box_out.string() + "'", dir), 0)
      << slurp(dir / "stderr.txt");
  const std::string box_exact = pose_error_of(slurp(box_out / "metrics.json"), "box");
  EXPECT_THAT(box_exact, HasSubstr("\"frames\":12"));
  EXPECT_LT(number_after(box_exact, "rotation_deg", "median"), 5.0) << box_exact;  // measured 0.32
  EXPECT_LT(number_after(box_exact, "position_m", "median"), 0.02) << box_exact;   // measured 0.0015
}

// Cross-robot data with registration: templates from r1, tests from r2 and r3; eval --register
// corrects the frames, prints the sensor pose's error before and after, writes registration.csv,
// and scores each robot apart.
TEST(EvalPoseCli, RegisterCorrectsAnotherRobotsFramesAndSaysByHowMuch) {
  ScratchDir dir;
  const auto data = dir / "xr", out = dir / "xr_out";
  ASSERT_EQ(run("synth --out '" + data.string() + "' --scenes window --train 4 --test 6 --train-robots r1 "
                "--test-robots r2,r3 --mount-bias 0.01,1",
                dir),
            0)
      << slurp(dir / "stderr.txt");
  ASSERT_EQ(run("eval '" + data.string() + "' --jobs 2 --register --out '" + out.string() + "'", dir), 0)
      << slurp(dir / "stderr.txt");
  const std::string text = slurp(dir / "stdout.txt");
  EXPECT_THAT(text, HasSubstr("Accuracy per robot"));
  EXPECT_THAT(text, HasSubstr("test frames corrected"));
  const std::string csv = slurp(out / "registration.csv");
  EXPECT_THAT(csv, HasSubstr("file,object,robot,applied,reason,fitness"));
  // Of the 12 test frames, most are corrected, and the corrected ones end nearer where the
  // reference sits than they began (the rotation after against before, per frame).
  std::istringstream rows(csv);
  std::string line;
  std::getline(rows, line);
  int corrected = 0, better = 0, frames = 0;
  while (std::getline(rows, line)) {
    ++frames;
    std::vector<std::string> f;
    std::string cell;
    for (std::istringstream in(line); std::getline(in, cell, ',');) f.push_back(cell);
    ASSERT_GE(f.size(), 15u) << line;  // the quoted reason may hold commas: the figures count from the end
    if (f[3] != "yes") continue;
    ++corrected;
    if (std::stod(f[f.size() - 1]) < std::stod(f[f.size() - 3])) ++better;  // rotation after < before, reference
  }
  EXPECT_EQ(frames, 12);
  EXPECT_GE(corrected, 8) << csv;
  EXPECT_EQ(better, corrected) << csv;
  EXPECT_THAT(slurp(out / "metrics.json"), HasSubstr("\"robots\":{\"r2\":"));

  // Registration needs the train frames: a store given instead is refused by name.
  EXPECT_EQ(run("eval '" + data.string() + "' --register --templates '" + (out / "templates").string() + "'", dir), 1);
  EXPECT_THAT(slurp(dir / "stderr.txt"), HasSubstr("registering frames needs the templates recorded from train/"));
}

}  // namespace
}  // namespace cbostm
