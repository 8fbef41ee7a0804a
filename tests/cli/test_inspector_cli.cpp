// The CLI and the one-frame API give the same answer on every frame: the whole sample dataset
// (`cboscan synth --seed 1`, the README's) and the real office1 frame. The CLI's JSON lines are
// read back field by field and held against the library's ObjectInspection, not against its JSON.
#include <cbostm/core/rotation.hpp>
#include <cbostm/inspector.hpp>
#include <cbostm/io/frame_io.hpp>

#include "run_command.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using cbostm::test::run_command;

const std::string kCboscan = CBOSTM_CBOSCAN;

// The value of "key": in one JSON line of `cboscan classify --json` (flat values, or the first
// number of an array), as text; nullopt when the key is absent.
std::optional<std::string> field(const std::string& line, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const auto at = line.find(k);
  if (at == std::string::npos) return std::nullopt;
  std::size_t i = at + k.size();
  if (line[i] == '[' || line[i] == '{') ++i;
  if (line[i] == '"') {
    const auto end = line.find('"', i + 1);
    return line.substr(i + 1, end - i - 1);
  }
  const auto end = line.find_first_of(",]}", i);
  return line.substr(i, end - i);
}

// Everything after "key":[ as the three numbers of an array.
std::vector<double> triple(const std::string& line, const std::string& key) {
  const std::string k = "\"" + key + "\":[";
  const auto at = line.find(k);
  if (at == std::string::npos) return {};
  std::istringstream in(line.substr(at + k.size(), line.find(']', at) - at - k.size()));
  std::vector<double> v;
  std::string item;
  while (std::getline(in, item, ',')) v.push_back(std::stod(item));
  return v;
}

double number(const std::string& line, const std::string& key) {
  const auto v = field(line, key);
  if (!v) ADD_FAILURE() << "no " << key << " in " << line;
  return v ? std::stod(*v) : std::nan("");
}

// The JSON's numbers carry 10 significant digits.
void expect_close(double json, double library) { EXPECT_NEAR(json, library, 1e-9 * std::max(1.0, std::abs(library))); }

void expect_same(const std::string& line, const cbostm::ObjectInspection& o) {
  SCOPED_TRACE(line);
  EXPECT_EQ(field(line, "object").value_or(""), o.object_id());
  EXPECT_EQ(field(line, "label").value_or(""), o.label);
  EXPECT_EQ(field(line, "best_match").value_or(""), o.match.best_match);
  EXPECT_EQ(field(line, "runner_up").value_or(""), o.match.runner_up.empty() ? "null" : o.match.runner_up);
  expect_close(number(line, "score"), o.match.score);
  expect_close(number(line, "runner_up_score"), o.match.runner_up_score);
  expect_close(number(line, "threshold"), o.match.threshold);
  EXPECT_EQ(field(line, "rejected").value_or(""), o.match.rejected ? "true" : "false");
  EXPECT_EQ(static_cast<std::size_t>(number(line, "points")), o.match.points);
  EXPECT_EQ(field(line, "label_from").value_or(""), o.label_from_angle ? "angle" : "templates");
  ASSERT_EQ(field(line, "pose").has_value(), o.pose.has_value());
  if (!o.pose) return;
  const std::vector<double> xyz = triple(line, "xyz");
  ASSERT_EQ(xyz.size(), 3U);
  for (int k = 0; k < 3; ++k) expect_close(xyz[k], o.pose->W_T_O.translation()[k]);
  const Eigen::Vector3d rpy = cbostm::rpy_deg_from_rotation(o.pose->W_T_O.linear());
  const std::vector<double> rpy_cli = triple(line, "rpy");
  ASSERT_EQ(rpy_cli.size(), 3U);
  for (int k = 0; k < 3; ++k) expect_close(rpy_cli[k], rpy[k]);
  expect_close(number(line, "fitness"), o.pose->fitness);
  ASSERT_EQ(field(line, "angle").has_value(), o.pose->angle_deg.has_value());
  if (o.pose->angle_deg) expect_close(number(line, "angle"), *o.pose->angle_deg);
}

// `cboscan classify FRAMES --json` against Inspector::inspect on every frame; returns the objects compared.
std::size_t compare_cli_and_library(const fs::path& site_file, const fs::path& templates,
                                    const std::vector<fs::path>& frames, const fs::path& list) {
  {
    std::ofstream out(list);
    for (const auto& f : frames) out << f.string() << "\n";
  }
  const auto r = run_command("xargs -a '" + list.string() + "' '" + kCboscan + "' classify --site '" +
                             site_file.string() + "' --templates '" + templates.string() + "' --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, std::vector<std::string>> lines_of;  // file -> its JSON lines, in order
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) lines_of[field(line, "file").value_or("")].push_back(line);

  const cbostm::Inspector inspector(site_file, templates);
  std::size_t compared = 0;
  for (const auto& f : frames) {
    const cbostm::FrameInspection got = inspector.inspect(cbostm::read_frame(f));
    const auto& lines = lines_of[f.string()];
    EXPECT_EQ(lines.size(), got.objects.size()) << f;
    for (std::size_t i = 0; i < std::min(lines.size(), got.objects.size()); ++i) expect_same(lines[i], got.objects[i]);
    compared += got.objects.size();
  }
  return compared;
}

std::vector<fs::path> frames_under(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".pcd") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(InspectorMatchesCli, EveryFrameOfTheSampleDataset) {
  const cbostm::test::TempDir tmp;
  const fs::path data = tmp / "sample";
  const auto synth = run_command("'" + kCboscan + "' synth --out '" + data.string() + "' --seed 1");
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  // Templates (and the dataset's references) as `cboscan eval` records them from train/.
  const auto eval = run_command("'" + kCboscan + "' eval '" + data.string() + "' --out '" + (tmp / "report").string() + "'");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  std::vector<fs::path> frames = frames_under(data / "test");
  ASSERT_GT(frames.size(), 100U);
  const std::size_t compared = compare_cli_and_library(data / "site.yaml", tmp / "report/templates", frames, tmp / "list");
  EXPECT_GE(compared, frames.size());
}

TEST(InspectorMatchesCli, TheRealOffice1Frame) {
  const fs::path office = fs::path(CBOSTM_EXTERNAL_DATA) / "pcl-test-kinect/office1.pcd";
  if (!fs::exists(office)) GTEST_SKIP() << office << " not present";
  const cbostm::test::TempDir tmp;
  const fs::path example = fs::path(CBOSTM_SOURCE_DIR) / "docs/examples/office1";
  EXPECT_EQ(compare_cli_and_library(example / "site.yaml", example / "templates", {office}, tmp / "list"), 1U);
}

}  // namespace
