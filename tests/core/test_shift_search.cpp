// The shift search (docs/method.md#shift-search): the area's grid read off half-cell counts at
// -1/0/+1 half cell. The zero shift must be exactly today's signature, whichever loop counts; a
// scene that sits a few centimetres off its area must match its template better with the search.
#include <cbostm/match/classifier.hpp>
#include <cbostm/core/error.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/match/recorder.hpp>
#include <cbostm/match/template_store.hpp>

#include "temp_dir.hpp"
#include "test_frames.hpp"

#include <cbostm/core/frame_camera.hpp>

#include <gtest/gtest.h>

namespace {

using cbostm::test::Box;

// A wall with an extinguisher on it and a box on the floor, seen from a robot's height.
std::vector<Box> scene(double dy) {
  const Eigen::Vector3d d(0.0, dy, 0.0);
  return {{Eigen::Vector3d(3.0, -3.0, 0.0), Eigen::Vector3d(3.1, 3.0, 3.0)},   // wall
          {Eigen::Vector3d(-1, -3, -0.1), Eigen::Vector3d(4, 3, 0.0)},         // floor
          {Eigen::Vector3d(2.84, -0.08, 0.45) + d, Eigen::Vector3d(3.0, 0.08, 1.05) + d},  // extinguisher
          {Eigen::Vector3d(2.2, 0.8, 0.0) + d, Eigen::Vector3d(2.6, 1.2, 0.5) + d}};       // a box
}

cbostm::AreaBox area(const Eigen::Vector3d& center, const Eigen::Vector3d& size, const Eigen::Vector3d& rpy) {
  cbostm::AreaBox a;
  a.center = center;
  a.size = size;
  a.rpy_deg = rpy;
  return a;
}

TEST(ShiftSearch, ZeroShiftIsExactlyThePlainCount) {
  const cbostm::Frame f = cbostm::test::render_boxes(scene(0.0), cbostm::test::look_at({0.8, 0.1, 1.0}, {3.0, 0.0, 0.8}), {}, 31);
  ASSERT_EQ(f.points.size(), 640U * 480U);
  struct Case {
    cbostm::AreaBox area;
    cbostm::GridShape grid;
  };
  const std::vector<Case> cases{
      {area({2.85, 0.0, 0.8}, {0.6, 0.6, 1.2}, {0, 0, 0}), {7, 5, 10}},
      {area({2.85, 0.0, 0.8}, {0.6, 0.6, 1.2}, {1.5, -2, 7}), {7, 5, 10}},
      {area({2.5, 0.5, 0.6}, {1.3, 1.3, 2.1}, {0, 0, 90}), {7, 5, 10}},
      {area({2.4, 1.0, 0.3}, {0.5, 0.5, 0.6}, {0, 0, 33}), {3, 4, 5}},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto& [a, grid] = cases[k];
    const auto plain = cbostm::count_area_occupancy_scalar(f.points, f.W_T_S, a, grid);
    ASSERT_GT(plain.points_in_area, 1000U) << k;
    const auto half = cbostm::count_half_cell_occupancy(f.points, f.W_T_S, a, grid);
    EXPECT_EQ(half.fine, (cbostm::GridShape{2 * grid.nx + 2, 2 * grid.ny + 2, 2 * grid.nz + 2})) << k;
    EXPECT_EQ(half.counts, cbostm::count_half_cell_occupancy_scalar(f.points, f.W_T_S, a, grid).counts)
        << k << " (" << cbostm::occupancy_kernel() << " loop)";
    const auto zero = cbostm::shifted_occupancy(half, Eigen::Vector3i::Zero());
    EXPECT_EQ(zero.counts, plain.counts) << k;
    EXPECT_EQ(zero.points_in_area, plain.points_in_area) << k;
    for (std::uint32_t min_points : {1U, 3U})
      EXPECT_EQ(cbostm::shifted_signatures(half, min_points).front().signature,
                cbostm::signature_from_counts(plain.counts, min_points))
          << k;
  }
}

// Reading the grid at +1 half cell along x is counting the area moved by half a cell along its x.
// Not bit-exact (the moved area maps points through other floats), so compare points, not bits.
TEST(ShiftSearch, AShiftIsTheAreaMovedByHalfACell) {
  const cbostm::Frame f = cbostm::test::render_boxes(scene(0.0), cbostm::test::look_at({0.8, 0.1, 1.0}, {3.0, 0.0, 0.8}), {}, 32);
  const cbostm::AreaBox a = area({2.85, 0.0, 0.8}, {0.6, 0.6, 1.2}, {0, 0, 20});
  const cbostm::GridShape grid{7, 5, 10};
  const auto half = cbostm::count_half_cell_occupancy(f.points, f.W_T_S, a, grid);
  for (const Eigen::Vector3i& s : {Eigen::Vector3i(1, 0, 0), Eigen::Vector3i(-1, 1, 0), Eigen::Vector3i(0, -1, 1)}) {
    cbostm::AreaBox moved = a;
    const Eigen::Vector3d step = a.size.cwiseQuotient(Eigen::Vector3d(grid.nx, grid.ny, grid.nz)) / 2.0;
    moved.center = a.W_T_A() * step.cwiseProduct(s.cast<double>());
    const auto want = cbostm::count_area_occupancy(f.points, f.W_T_S, moved, grid);
    const auto got = cbostm::shifted_occupancy(half, s);
    std::size_t moved_points = 0;
    for (std::size_t i = 0; i < want.counts.size(); ++i)
      moved_points += static_cast<std::size_t>(std::abs(static_cast<long>(want.counts[i]) - static_cast<long>(got.counts[i])));
    EXPECT_LE(moved_points, want.points_in_area / 1000 + 2) << s.transpose();
  }
  EXPECT_THROW((void)cbostm::shifted_occupancy(half, Eigen::Vector3i(2, 0, 0)), cbostm::Error);
}

const char* kSite = R"(objects:
  - id: ext_1
    model: extinguisher
    area: { center: [2.85, 0.0, 0.8], size: [0.6, 0.6, 1.2] }
    grid: [7, 5, 10]
    labels: [present, missing]
    shift_search: true
)";

// Templates from frames of the scene where the site says; the test frame sees it 8 cm to the side
// (what a localisation error does): with the search the best template scores higher.
TEST(ShiftSearch, ASceneEightCentimetresOffMatchesItsTemplateBetter) {
  cbostm::test::TempDir dir;
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", kSite));
  const cbostm::ObjectSpec& o = site.objects[0];
  ASSERT_TRUE(o.shift_search);
  cbostm::ObjectSpec plain_spec = o;
  plain_spec.shift_search = false;
  const Eigen::Isometry3d W_T_S = cbostm::test::look_at({0.8, 0.1, 1.0}, {3.0, 0.0, 0.8});
  std::vector<cbostm::Template> templates;
  for (std::uint64_t seed : {41, 42, 43}) {
    const auto f = cbostm::test::render_boxes(scene(0.0), W_T_S, {}, seed);
    templates.push_back(cbostm::record_template(f, f.W_T_S, o, "present", "r1", "2026-12-12T00:00:00Z"));
  }
  std::vector<const cbostm::Template*> pointers;
  for (const auto& t : templates) pointers.push_back(&t);
  const cbostm::ObjectMatcher search(o, pointers);
  const cbostm::ObjectMatcher plain(plain_spec, pointers);

  const auto centred = cbostm::test::render_boxes(scene(0.0), W_T_S, {}, 50);
  EXPECT_EQ(search.classify(centred, centred.W_T_S).shift, Eigen::Vector3i::Zero());

  const auto off = cbostm::test::render_boxes(scene(0.08), W_T_S, {}, 51);
  const auto with = search.classify(off, off.W_T_S);
  const auto without = plain.classify(off, off.W_T_S);
  EXPECT_EQ(without.shift, Eigen::Vector3i::Zero());
  EXPECT_GT(with.score, without.score + 2.0 / static_cast<double>(o.grid.cells()));
  // The scene moved towards +y of the area, and so did the reading.
  EXPECT_EQ(with.shift.y(), 1);
  EXPECT_EQ(with.points, without.points);

  // The whole-site path reads the same half-cell counts.
  cbostm::TemplateStore store(dir / "templates");
  for (const auto& t : templates) (void)store.add(t);
  cbostm::SiteClassifier sc(site, store);
  const auto results = sc.classify(off, off.W_T_S);
  ASSERT_EQ(results.size(), 1U);
  // It reads them over the pixels the area projects to, and by sight: as the matcher does given the camera.
  const auto K = cbostm::frame_camera(off);
  ASSERT_TRUE(K);
  const auto seen = search.classify(off, off.W_T_S, &*K);
  EXPECT_EQ(seen.points, with.points);
  EXPECT_DOUBLE_EQ(results[0].score, seen.score);
  EXPECT_EQ(results[0].shift, seen.shift);
  EXPECT_EQ(results[0].signature, seen.signature);
}

TEST(ShiftSearch, SiteKeyIsABoolean) {
  cbostm::test::TempDir dir;
  std::string text = kSite;
  text.replace(text.find("shift_search: true"), 18, "shift_search: maybe");
  EXPECT_THROW((void)cbostm::load_site(dir.write("site.yaml", text)), cbostm::Error);
  text.replace(text.find("shift_search: maybe"), 19, "shift_search: false");
  EXPECT_FALSE(cbostm::load_site(dir.write("site.yaml", text)).objects[0].shift_search);
  text.replace(text.find("shift_search: false"), 19, "min_points: 1");
  EXPECT_TRUE(cbostm::load_site(dir.write("site.yaml", text)).objects[0].shift_search);  // the default
}

}  // namespace
