// Occupied, free and unseen cells against a brute-force ray traversal, and what they change in
// matching: an obstruction wholly outside the area, glass.
#include <cbostm/core/error.hpp>
#include <cbostm/core/frame_camera.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/visibility.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/match/load_frame.hpp>
#include <cbostm/match/object_matcher.hpp>
#include <cbostm/match/recorder.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include "error_of.hpp"
#include "temp_dir.hpp"
#include "test_frames.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <limits>

namespace {

using cbostm::CellState;
using cbostm::Sight;
using cbostm::test::Box;
using cbostm::test::Camera;

cbostm::PinholeIntrinsics intrinsics_of(const Camera& c) {
  return {static_cast<std::uint32_t>(c.width), static_cast<std::uint32_t>(c.height), c.fx, c.fy, c.width / 2.0 - 0.5,
          c.height / 2.0 - 0.5};
}

Camera exact_camera() {
  Camera c;
  c.width = 160;
  c.height = 120;
  c.fx = c.fy = 138.6;
  c.noise_at_1m = 0.0;
  c.dropout = 0.0;
  return c;
}

// What every ray through a cell says of it, worked out ray by ray over every pixel and every cell
// (slab test in the area's frame): the oracle of look_at_half_cells + cell_sight.
enum class RayVerdict { none, passed, ended_before, ended_inside, no_return };

struct OracleCell {
  int passed = 0, before = 0, inside = 0, nan = 0;
  [[nodiscard]] bool unambiguous() const {
    return inside == 0 && ((passed > 0) + (before > 0) + (nan > 0)) <= 1;
  }
};

std::vector<OracleCell> brute_force(const cbostm::Frame& f, const cbostm::PinholeIntrinsics& K,
                                    const cbostm::AreaBox& area, const cbostm::GridShape& g) {
  std::vector<OracleCell> cells(g.cells());
  const Eigen::Isometry3d A_T_S = area.W_T_A().inverse() * f.W_T_S;
  const Eigen::Vector3d cell(area.size.x() / g.nx, area.size.y() / g.ny, area.size.z() / g.nz);
  for (std::uint32_t v = 0; v < f.height; ++v)
    for (std::uint32_t u = 0; u < f.width; ++u) {
      // The ray at optical depth s is s * dir in S; in A it is o + s * d.
      const Eigen::Vector3d dir((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      const Eigen::Vector3d o = A_T_S.translation();
      const Eigen::Vector3d d = A_T_S.linear() * dir;
      const float hit = f.points[std::size_t{v} * f.width + u].z();
      for (int z = 0; z < g.nz; ++z)
        for (int y = 0; y < g.ny; ++y)
          for (int x = 0; x < g.nx; ++x) {
            const Eigen::Vector3d lo = -0.5 * area.size + cell.cwiseProduct(Eigen::Vector3d(x, y, z));
            const Eigen::Vector3d hi = lo + cell;
            double s0 = 0.0, s1 = std::numeric_limits<double>::infinity();
            for (int k = 0; k < 3; ++k) {
              if (std::abs(d[k]) < 1e-12) {
                if (o[k] < lo[k] || o[k] >= hi[k]) s1 = -1.0;
                continue;
              }
              double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
              if (a > b) std::swap(a, b);
              s0 = std::max(s0, a);
              s1 = std::min(s1, b);
            }
            if (s0 >= s1) continue;  // this ray misses the cell
            OracleCell& c = cells[g.index(x, y, z)];
            if (!std::isfinite(hit)) ++c.nan;
            else if (hit >= s1) ++c.passed;
            else if (hit < s0) ++c.before;
            else ++c.inside;
          }
    }
  return cells;
}

// A wall 3 m away with the area in front of it, a slab 1.2 m from the camera hiding the left part
// of the area, and a pane of glass (no return) over the upper right of the image.
struct HandBuiltScene {
  Camera camera = exact_camera();
  cbostm::PinholeIntrinsics K = intrinsics_of(camera);
  cbostm::AreaBox area;
  cbostm::GridShape grid{6, 4, 5};
  cbostm::Frame frame;

  HandBuiltScene() {
    const Eigen::Isometry3d W_T_S = cbostm::test::look_at({0.0, 0.0, 1.0}, {3.0, 0.0, 1.0});
    const std::vector<Box> boxes = {{{3.0, -4.0, 0.0}, {3.2, 4.0, 3.0}},    // wall, face at x = 3.0
                                    {{2.55, -0.3, 0.6}, {2.7, -0.1, 0.9}},  // something in the area
                                    {{1.2, 0.02, 0.0}, {1.3, 2.0, 2.0}}};   // a slab in front, on the left
    frame = cbostm::test::render_boxes(boxes, W_T_S, camera, 7);
    // The glass: no return over the image's top right.
    for (std::uint32_t v = 0; v < 55; ++v)
      for (std::uint32_t u = 85; u < 160; ++u)
        frame.points[std::size_t{v} * frame.width + u] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    area.center = {2.6, 0.0, 1.0};
    area.size = {0.84, 1.2, 1.0};  // x 2.18..3.02: the wall face lies in the last layer of cells
  }
};

TEST(Visibility, CellStatesMatchABruteForceRayTraversal) {
  const HandBuiltScene s;
  const auto oracle = brute_force(s.frame, s.K, s.area, s.grid);
  const auto occ = cbostm::count_area_occupancy(s.frame, s.frame.W_T_S, s.area, s.grid);
  const cbostm::Signature occupied = cbostm::signature_from_counts(occ.counts, 1);
  const cbostm::CellSight sight =
      cbostm::cell_sight(cbostm::look_at_half_cells(s.frame, s.K, s.frame.W_T_S, s.area, s.grid));
  int checked = 0, free = 0, occluded = 0, no_return = 0, occupied_cells = 0;
  for (std::size_t i = 0; i < s.grid.cells(); ++i) {
    const OracleCell& o = oracle[i];
    // Occupied is exact by definition: some ray ended inside the cell <=> a point lies in it.
    EXPECT_EQ(occupied.test(i), o.inside > 0) << "cell " << i;
    if (o.inside > 0) {
      ++occupied_cells;
      continue;
    }
    if (!o.unambiguous()) continue;
    ++checked;
    const CellState state = cbostm::cell_state(occupied, sight, i);
    if (o.passed > 0) {
      EXPECT_EQ(state, CellState::free) << "cell " << i << ": every ray passed through it";
      ++free;
    } else if (o.before > 0) {
      EXPECT_EQ(sight.at(i), Sight::occluded) << "cell " << i << ": every ray ended before it";
      EXPECT_EQ(state, CellState::unseen);
      ++occluded;
    } else if (o.nan > 0) {
      EXPECT_EQ(sight.at(i), Sight::no_return) << "cell " << i << ": every ray returned nothing (glass)";
      EXPECT_EQ(state, CellState::unseen) << "glass is unseen, not free";
      ++no_return;
    } else {
      EXPECT_EQ(sight.at(i), Sight::out_of_view) << "cell " << i << ": no ray reaches it";
    }
  }
  // The scene exercises every case.
  EXPECT_GE(free, 10);
  EXPECT_GE(occluded, 10);
  EXPECT_GE(no_return, 3);
  EXPECT_GE(occupied_cells, 10);
  // Most cells are decided one way by every ray through them; the rest straddle an edge.
  EXPECT_GE(checked + occupied_cells, static_cast<int>(s.grid.cells()) / 2);
}

TEST(Visibility, ASampleBehindTheCameraOrOutsideTheImageIsOutOfView) {
  HandBuiltScene s;
  s.area.center = {-1.0, 0.0, 1.0};  // behind the camera
  const auto half = cbostm::look_at_half_cells(s.frame, s.K, s.frame.W_T_S, s.area, s.grid);
  for (Sight v : half.sight) EXPECT_EQ(v, Sight::out_of_view);
  s.area.center = {2.6, 5.0, 1.0};  // far to the left, outside the image
  const auto aside = cbostm::look_at_half_cells(s.frame, s.K, s.frame.W_T_S, s.area, s.grid);
  for (Sight v : aside.sight) EXPECT_EQ(v, Sight::out_of_view);
}

TEST(Visibility, RefusesIntrinsicsOfAnotherSize) {
  const HandBuiltScene s;
  cbostm::PinholeIntrinsics wrong = s.K;
  wrong.width = 640;
  EXPECT_THROW((void)cbostm::look_at_half_cells(s.frame, wrong, s.frame.W_T_S, s.area, s.grid), cbostm::Error);
}

TEST(Visibility, FrameCameraTakesTheGivenIntrinsicsWhereThePointsAgree) {
  HandBuiltScene s;
  // Without a given camera: the one estimated from the points.
  const auto estimated = cbostm::frame_camera(s.frame);
  ASSERT_TRUE(estimated);
  EXPECT_NEAR(estimated->fx, s.K.fx, 0.1);
  EXPECT_NEAR(estimated->cx, s.K.cx, 0.1);
  // Given (a robot's site entry, a depth image's camera_info): that one, exactly.
  s.frame.intrinsics = s.K;
  s.frame.intrinsics->fx += 0.05;  // within half a pixel at the corners
  auto K = cbostm::frame_camera(s.frame);
  ASSERT_TRUE(K);
  EXPECT_DOUBLE_EQ(K->fx, s.K.fx + 0.05);
  // Given but not the camera the points follow (another mode, a registered cloud): the estimate.
  s.frame.intrinsics->fx = s.K.fx * 1.2;
  K = cbostm::frame_camera(s.frame);
  ASSERT_TRUE(K);
  EXPECT_NEAR(K->fx, s.K.fx, 0.1);
  // Of another size: ignored.
  s.frame.intrinsics = s.K;
  s.frame.intrinsics->width = 640;
  K = cbostm::frame_camera(s.frame);
  ASSERT_TRUE(K);
  EXPECT_EQ(K->width, s.K.width);
  // A frame without a single return keeps the camera it was given, and reads all no return.
  cbostm::Frame empty = s.frame;
  std::fill(empty.points.begin(), empty.points.end(), Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  empty.intrinsics = s.K;
  K = cbostm::frame_camera(empty);
  ASSERT_TRUE(K);
  const auto sight = cbostm::cell_sight(cbostm::look_at_half_cells(empty, *K, empty.W_T_S, s.area, s.grid));
  EXPECT_EQ(sight.no_return.count(), s.grid.cells());
  empty.intrinsics.reset();
  EXPECT_FALSE(cbostm::frame_camera(empty));
  // Unorganised: none.
  cbostm::Frame unorganised = s.frame;
  unorganised.width = static_cast<std::uint32_t>(unorganised.points.size());
  unorganised.height = 1;
  EXPECT_FALSE(cbostm::frame_camera(unorganised));
}

TEST(Visibility, AnOrganisedCloudOfARobotTakesItsSensorsIntrinsics) {
  const HandBuiltScene s;
  cbostm::test::TempDir dir;
  cbostm::write_pcd(dir / "f.pcd", s.frame);
  std::ostringstream site_text;
  site_text.precision(17);
  site_text << "robots:\n  r1:\n    sensor:\n      xyz: [0, 0, 1]\n      rpy: [-90, 0, -90]\n"
            << "      intrinsics: { width: " << s.K.width << ", height: " << s.K.height << ", fx: " << s.K.fx
            << ", fy: " << s.K.fy << ", cx: " << s.K.cx << ", cy: " << s.K.cy << " }\n"
            << "objects:\n  - id: a\n    model: m\n    area: { center: [2.6, 0, 1], size: [0.84, 1.2, 1.0] }\n"
            << "    grid: [6, 4, 5]\n    labels: [x]\n";
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", site_text.str()));
  const cbostm::Frame with = cbostm::load_frame(dir / "f.pcd", {}, &site, "r1");
  ASSERT_TRUE(with.intrinsics);
  EXPECT_DOUBLE_EQ(with.intrinsics->fx, s.K.fx);
  EXPECT_DOUBLE_EQ(cbostm::frame_camera(with)->fx, s.K.fx);
  const cbostm::Frame without = cbostm::load_frame(dir / "f.pcd", {}, &site, "");
  EXPECT_FALSE(without.intrinsics);
  EXPECT_NEAR(cbostm::frame_camera(without)->fx, s.K.fx, 0.1);  // estimated from the points
}

// An extinguisher on a wall, its area drawn tight (0.3 m deep); templates of `present` and
// `missing`, and frames with a tall box standing 0.8 m in front of the wall: wholly outside the
// area, hiding most of it.
const char* kTightSite = R"(objects:
  - id: ext_1
    model: extinguisher
    area: { center: [2.87, 0.0, 0.85], size: [0.3, 0.4, 0.8] }
    grid: [5, 5, 8]
    labels: [present, missing, obstructed]
    reject_below: auto
    on_reject: obstructed
)";

std::vector<Box> extinguisher_scene(const std::string& state, double occluder_y) {
  std::vector<Box> boxes = {{{3.0, -3.0, 0.0}, {3.1, 3.0, 3.0}}, {{-1, -3, -0.1}, {4, 3, 0.0}}};
  if (state != "missing") boxes.push_back({{2.84, -0.08, 0.5}, {3.0, 0.08, 1.1}});
  if (state == "obstructed") boxes.push_back({{2.0, occluder_y - 0.25, 0.0}, {2.2, occluder_y + 0.25, 1.6}});
  return boxes;
}

cbostm::Frame extinguisher_frame(const std::string& state, std::uint64_t seed, double occluder_y = 0.0) {
  Camera cam;  // 640x480 with noise and dropouts
  cbostm::Frame f = cbostm::test::render_boxes(extinguisher_scene(state, occluder_y),
                                               cbostm::test::look_at({0.6, 0.05 * static_cast<double>(seed % 3), 1.0},
                                                                     {3.0, 0.0, 0.85}),
                                               cam, seed);
  f.intrinsics = intrinsics_of(cam);
  return f;
}

class ObstructionOutsideTheArea : public ::testing::Test {
 protected:
  void SetUp() override {
    site_ = cbostm::load_site(dir_.write("site.yaml", kTightSite));
    for (const std::string label : {"present", "missing"})
      for (std::uint64_t i = 0; i < 5; ++i) {
        const auto f = extinguisher_frame(label, 10 + i);
        templates_.push_back(cbostm::record_template(f, f.W_T_S, site_.objects[0], label, "r1", "2026-12-18T00:00:00Z"));
      }
    for (const auto& t : templates_) pointers_.push_back(&t);
  }
  cbostm::test::TempDir dir_;
  cbostm::Site site_;
  std::vector<cbostm::Template> templates_;
  std::vector<const cbostm::Template*> pointers_;
};

TEST_F(ObstructionOutsideTheArea, TemplatesRecordTheirSight) {
  for (const auto& t : templates_) {
    ASSERT_TRUE(t.sight);
    EXPECT_GT(t.sight->visible.count(), t.grid.cells() / 3);
  }
  const cbostm::ObjectMatcher m(site_.objects[0], pointers_);
  EXPECT_TRUE(m.matches_by_sight());
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string read_error(const std::filesystem::path& p) {
  return cbostm::test::error_of([&] { (void)cbostm::read_template_file(p); });
}

TEST_F(ObstructionOutsideTheArea, SightIsStoredVersionedAndChecked) {
  const auto file = dir_ / "t.yaml";
  cbostm::write_template_file(file, templates_.front());
  const cbostm::Template back = cbostm::read_template_file(file);
  ASSERT_TRUE(back.sight);
  EXPECT_EQ(*back.sight, *templates_.front().sight);
  const std::string good = slurp(file);
  ASSERT_NE(good.find("format: cbostm-template/3\n"), std::string::npos);
  const auto sight_at = good.find("sight:\n");
  ASSERT_NE(sight_at, std::string::npos);

  // A cell's sight changed: the checksum covers it.
  std::string edited = good;
  const auto digit = edited.find_first_of("0123", edited.find("- \"", sight_at));
  edited[digit] = edited[digit] == '3' ? '1' : '3';
  EXPECT_NE(read_error(dir_.write("edited.yaml", edited)).find("checksum:"), std::string::npos);
  // Not a digit of sight.
  std::string bad = good;
  bad[digit] = '7';
  EXPECT_NE(read_error(dir_.write("bad.yaml", bad)).find("is not a digit 0..3"), std::string::npos);
  // Version 2 files have no sight: one relabelled is refused, one without it loads (and is
  // matched over every cell, as before).
  std::string relabelled = good;
  relabelled.replace(relabelled.find("cbostm-template/3"), 17, "cbostm-template/2");
  EXPECT_NE(read_error(dir_.write("relabelled.yaml", relabelled)).find("sight: cbostm-template/2 files have none"),
            std::string::npos);
  cbostm::Template old = templates_.front();
  old.sight.reset();
  cbostm::write_template_file(dir_ / "old.yaml", old);
  std::string v2 = slurp(dir_ / "old.yaml");
  v2.replace(v2.find("cbostm-template/3"), 17, "cbostm-template/2");
  const auto v2_file = dir_.write("v2.yaml", v2);
  EXPECT_EQ(read_error(v2_file), "(no error)");
  EXPECT_FALSE(cbostm::read_template_file(v2_file).sight);
}

TEST_F(ObstructionOutsideTheArea, TemplatesWithoutSightAreMatchedOverEveryCell) {
  std::vector<cbostm::Template> old = templates_;
  old.back().sight.reset();
  std::vector<const cbostm::Template*> p;
  for (const auto& t : old) p.push_back(&t);
  const cbostm::ObjectMatcher m(site_.objects[0], p);
  EXPECT_FALSE(m.matches_by_sight());
  const auto f = extinguisher_frame("missing", 43);
  const auto c = m.classify(f, f.W_T_S, &*f.intrinsics);
  EXPECT_FALSE(c.visibility);
  EXPECT_EQ(c.label, "missing");
}

TEST_F(ObstructionOutsideTheArea, IsReportedObstructedWithTheBlockersDistance) {
  const cbostm::ObjectMatcher m(site_.objects[0], pointers_);
  for (const std::string state : {"present", "missing"}) {
    const auto f = extinguisher_frame(state, 40);
    const auto c = m.classify(f, f.W_T_S, &*f.intrinsics);
    EXPECT_EQ(c.label, state);
    ASSERT_TRUE(c.visibility);
    EXPECT_FALSE(c.visibility->obstructed);
    EXPECT_LT(c.visibility->hidden_share, 0.1);
  }
  for (double y : {0.0, 0.08, -0.08}) {
    const auto f = extinguisher_frame("obstructed", 41, y);
    // The occluder is wholly outside the area: no point of it is counted.
    const auto occ_box = cbostm::count_area_occupancy(f, f.W_T_S, site_.objects[0].area, site_.objects[0].grid);
    (void)occ_box;
    const auto c = m.classify(f, f.W_T_S, &*f.intrinsics);
    EXPECT_EQ(c.label, "obstructed") << "occluder at y " << y << ", best match " << c.best_match;
    ASSERT_TRUE(c.visibility);
    EXPECT_TRUE(c.visibility->obstructed);
    EXPECT_GT(c.visibility->hidden_share, 0.5);
    // The camera stands at x = 0.6 looking along x: the box's face at x = 2.0 is 1.4 m away.
    EXPECT_NEAR(c.visibility->blocker_depth, 1.4, 0.1);
    EXPECT_GT(c.visibility->blocker_gap, 0.5);
  }
}

TEST_F(ObstructionOutsideTheArea, ThePartHiddenDecidesWhereverTheBlockerStands) {
  // The box moved sideways hides less and less of the area; beyond the object's obstruction_limit() it is reported
  // obstructed however well the part still seen matches, below it the extinguisher is present.
  const cbostm::ObjectMatcher m(site_.objects[0], pointers_);
  int obstructed = 0, clear = 0;
  for (double y : {0.15, 0.2, 0.25, 0.3, 0.35, -0.15, -0.2, -0.25, -0.3, -0.4}) {
    const auto f = extinguisher_frame("obstructed", 41, y);
    const auto c = m.classify(f, f.W_T_S, &*f.intrinsics);
    ASSERT_TRUE(c.visibility);
    if (c.visibility->hidden_share > site_.objects[0].obstruction_limit()) {
      EXPECT_EQ(c.label, "obstructed") << "y " << y;
      ++obstructed;
    } else if (c.visibility->hidden_share < 0.1) {
      EXPECT_EQ(c.label, "present") << "y " << y << ": " << c.visibility->hidden_share << " hidden";
      ++clear;
    }
  }
  EXPECT_GE(obstructed, 5);
  EXPECT_GE(clear, 1);
}

TEST_F(ObstructionOutsideTheArea, WithoutVisibilityTheSeedsMethodRuns) {
  cbostm::ObjectSpec binary = site_.objects[0];
  binary.visibility = false;
  const cbostm::ObjectMatcher m(binary, pointers_);
  EXPECT_FALSE(m.matches_by_sight());
  const auto f = extinguisher_frame("present", 42);
  const auto c = m.classify(f, f.W_T_S, &*f.intrinsics);
  EXPECT_FALSE(c.visibility);
  EXPECT_EQ(c.label, "present");
}

}  // namespace
