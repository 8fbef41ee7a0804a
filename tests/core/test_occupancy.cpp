// The fused register-crop-voxelise pass against a plain double-precision oracle, on organised
// 640x480 frames with noise and missing returns.
#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/rotation.hpp>

#include "test_frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using cbostm::test::Box;

// Cell of p (sensor frame), or -1; computed the slow, obvious way.
long oracle_cell(const Eigen::Vector3f& p, const Eigen::Isometry3d& W_T_S, const cbostm::AreaBox& area,
                 const cbostm::GridShape& g) {
  if (!p.allFinite()) return -1;
  const Eigen::Vector3d a = area.W_T_A().inverse() * (W_T_S * p.cast<double>()) + area.size / 2.0;
  const Eigen::Vector3d u = a.cwiseQuotient(area.size).cwiseProduct(Eigen::Vector3d(g.nx, g.ny, g.nz));
  const long x = static_cast<long>(std::floor(u.x())), y = static_cast<long>(std::floor(u.y())), z = static_cast<long>(std::floor(u.z()));
  if (x < 0 || y < 0 || z < 0 || x >= g.nx || y >= g.ny || z >= g.nz) return -1;
  return x + g.nx * (y + static_cast<long>(g.ny) * z);
}

struct Scene {
  std::vector<Box> boxes;
  cbostm::AreaBox area;
  cbostm::GridShape grid{7, 5, 10};
  Eigen::Isometry3d W_T_S;
};

Scene extinguisher_on_wall() {
  Scene s;
  s.boxes = {{{3.0, -3.0, 0.0}, {3.1, 3.0, 3.0}},         // wall 2.5 m ahead
             {{-1, -3, -0.1}, {4, 3, 0.0}},                // floor
             {{2.8, -0.1, 0.5}, {3.0, 0.1, 1.1}}};         // an extinguisher-sized block on it
  s.area.center = {2.8, 0.0, 0.8};
  s.area.size = {0.6, 0.5, 1.0};
  s.area.rpy_deg = {0, 0, 8};  // slightly turned, so the box axes are not the world's
  s.W_T_S = cbostm::test::look_at({0.5, 0.3, 1.0}, {3.0, 0.0, 0.8});
  return s;
}

TEST(Occupancy, MatchesTheOracleOnAnOrganisedNoisyFrame) {
  const Scene s = extinguisher_on_wall();
  const cbostm::Frame f = cbostm::test::render_boxes(s.boxes, s.W_T_S, {}, 11);
  ASSERT_EQ(f.points.size(), 640U * 480U);
  std::vector<std::uint32_t> expected(s.grid.cells(), 0);
  std::size_t inside = 0;
  for (const auto& p : f.points)
    if (const long c = oracle_cell(p, s.W_T_S, s.area, s.grid); c >= 0) ++expected[static_cast<std::size_t>(c)], ++inside;
  const auto occ = cbostm::count_area_occupancy(f.points, s.W_T_S, s.area, s.grid);
  ASSERT_GT(inside, 1000U);
  // Float against double may move a point sitting exactly on a cell face; allow a handful.
  EXPECT_NEAR(static_cast<double>(occ.points_in_area), static_cast<double>(inside), inside * 1e-3);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) moved += static_cast<std::size_t>(std::abs(static_cast<long>(expected[i]) - static_cast<long>(occ.counts[i])));
  EXPECT_LE(moved, inside / 500 + 2);
  EXPECT_EQ(cbostm::signature_from_counts(occ.counts, 1), cbostm::signature_from_counts(expected, 1));
}

TEST(Occupancy, NanAndInfPointsNeverCount) {
  const Scene s = extinguisher_on_wall();
  cbostm::Frame f = cbostm::test::render_boxes(s.boxes, s.W_T_S, {}, 12);
  const auto before = cbostm::count_area_occupancy(f.points, s.W_T_S, s.area, s.grid);
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < f.points.size(); i += 7) {
    if (!f.points[i].allFinite()) continue;
    f.points[i] = (i % 3 == 0) ? Eigen::Vector3f(inf, 0, 1) : (i % 3 == 1) ? Eigen::Vector3f(0, -inf, nan) : Eigen::Vector3f(nan, 0, 0);
  }
  const auto after = cbostm::count_area_occupancy(f.points, s.W_T_S, s.area, s.grid);
  EXPECT_LT(after.points_in_area, before.points_in_area);
  std::size_t finite_inside = 0;
  for (const auto& p : f.points) finite_inside += oracle_cell(p, s.W_T_S, s.area, s.grid) >= 0;
  EXPECT_NEAR(static_cast<double>(after.points_in_area), static_cast<double>(finite_inside), finite_inside * 1e-3 + 2);
}

TEST(Occupancy, MinPointsThresholdsTheSignature) {
  const std::vector<std::uint32_t> counts{0, 1, 2, 3, 10};
  EXPECT_EQ(cbostm::signature_from_counts(counts, 1).count(), 4U);
  EXPECT_EQ(cbostm::signature_from_counts(counts, 3).count(), 2U);
}

TEST(Occupancy, CropReturnsWorldPointsInsideTheBox) {
  const Scene s = extinguisher_on_wall();
  const cbostm::Frame f = cbostm::test::render_boxes(s.boxes, s.W_T_S, {}, 13);
  const auto cropped = cbostm::crop_to_area(f.points, s.W_T_S, s.area);
  const auto occ = cbostm::count_area_occupancy(f.points, s.W_T_S, s.area, cbostm::GridShape{1, 1, 1});
  EXPECT_EQ(cropped.size(), occ.points_in_area);
  const Eigen::Isometry3d A_T_W = s.area.W_T_A().inverse();
  for (const auto& p : cropped) {
    const Eigen::Vector3d a = A_T_W * p.cast<double>();
    EXPECT_LE((a.cwiseAbs() - s.area.size / 2).maxCoeff(), 1e-4);
  }
}

TEST(Occupancy, EmptyFrameGivesEmptyCounts) {
  const Scene s = extinguisher_on_wall();
  const auto occ = cbostm::count_area_occupancy({}, s.W_T_S, s.area, s.grid);
  EXPECT_EQ(occ.points_in_area, 0U);
  EXPECT_EQ(occ.counts.size(), 350U);
}

}  // namespace
