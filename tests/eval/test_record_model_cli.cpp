// `cboscan record --reference-model`: a model file becomes the templates' pose reference, placed by
// its own VIEWPOINT or --reference-pose; eval then measures the door's angle against it.
#include "pose_cli_util.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>


namespace cbostm {
namespace {

using evaltest::number_after;
using evaltest::pose_error_of;
using evaltest::run;
using evaltest::ScratchDir;
using evaltest::slurp;
using ::testing::HasSubstr;

TEST(RecordModelCli, ModelReferenceGivesTheDoorAngle) {
  ScratchDir dir;
  const auto data = dir / "data", store = dir / "store", out = dir / "out";
  ASSERT_EQ(run("synth --out '" + data.string() + "' --scenes door --train 1 --test 3 --seed 5", dir), 0)
      << slurp(dir / "stderr.txt");
  const std::string site = "--site '" + (data / "site.yaml").string() + "' --templates '" + store.string() + "'";
  for (const std::string door : {"door_101", "door_102"}) {
    for (const std::string label : {"closed", "open_22.5", "open_45", "open_67.5", "open_90"}) {
      // The closed leaf's model, placed where its file's VIEWPOINT says; the other labels without.
      const std::string model =
          label == "closed" ? " --reference-model '" + (data / "references" / (door + ".pcd")).string() + "'" : "";
      ASSERT_EQ(run("record '" + (data / "train" / door / label).string() + "' " + site + " --object " + door +
                        " --label " + label + model,
                    dir),
                0)
          << slurp(dir / "stderr.txt");
    }
  }
  std::size_t models = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(store))
    if (e.path().string().ends_with(".model.pcd")) ++models;
  EXPECT_EQ(models, 2U);  // one copy per object, named by its closed template

  ASSERT_EQ(run("eval '" + data.string() + "' --jobs 2 --sensor-truth --templates '" + store.string() + "' --out '" +
                    out.string() + "'",
                dir),
            0)
      << slurp(dir / "stderr.txt");
  const std::string door = pose_error_of(slurp(out / "metrics.json"), "door");
  EXPECT_LT(number_after(door, "angle_deg", "median"), 2.0) << door;
  EXPECT_LT(number_after(door, "angle_deg", "p95"), 5.0) << door;

  // Refused before anything is written: a model that is not a cloud, and --reference with a model.
  const auto bad = dir / "bad.pcd";
  { std::ofstream(bad) << "not a point cloud\n"; }
  const auto before = std::distance(std::filesystem::recursive_directory_iterator(store), {});
  EXPECT_EQ(run("record '" + (data / "train" / "door_101" / "closed").string() + "' " + site +
                    " --object door_101 --label closed --reference-model '" + bad.string() + "'",
                dir),
            1);
  EXPECT_THAT(slurp(dir / "stderr.txt"), HasSubstr("bad.pcd"));
  EXPECT_EQ(std::distance(std::filesystem::recursive_directory_iterator(store), {}), before);
  EXPECT_NE(run("record '" + (data / "train" / "door_101" / "closed").string() + "' " + site +
                    " --object door_101 --label closed --reference --reference-model '" + bad.string() + "'",
                dir),
            0);
}

}  // namespace
}  // namespace cbostm
