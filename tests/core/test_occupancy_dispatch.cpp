// count_area_occupancy picks its loop at run time (AVX2 where the CPU has it); whichever it runs,
// it must count exactly what the portable scalar loop counts: same cells, same totals.
#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/rotation.hpp>

#include "test_frames.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace {

using cbostm::test::Box;

void expect_same(const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& W_T_S, const cbostm::AreaBox& area,
                 const cbostm::GridShape& grid, const std::string& what) {
  const auto fast = cbostm::count_area_occupancy(points, W_T_S, area, grid);
  const auto ref = cbostm::count_area_occupancy_scalar(points, W_T_S, area, grid);
  EXPECT_EQ(fast.points_in_area, ref.points_in_area) << what;
  ASSERT_EQ(fast.counts.size(), ref.counts.size()) << what;
  std::size_t cells_differ = 0;
  for (std::size_t i = 0; i < ref.counts.size(); ++i) cells_differ += fast.counts[i] != ref.counts[i];
  EXPECT_EQ(cells_differ, 0U) << what << " (" << cbostm::occupancy_kernel() << " loop)";
}

// A corridor wall with a door-sized recess and a box on the floor, seen from a robot's height.
std::vector<Box> corridor() {
  return {{{3.0, -4.0, 0.0}, {3.1, 4.0, 3.0}},   // wall 3 m ahead
          {{-1, -4, -0.1}, {4, 4, 0.0}},          // floor
          {{2.9, -0.5, 0.0}, {3.0, 0.5, 2.0}},    // door leaf in the recess
          {{2.2, 0.8, 0.0}, {2.6, 1.2, 0.5}}};    // a box in front of the wall
}

TEST(OccupancyDispatch, KernelMatchesTheCpu) {
  const std::string kernel = cbostm::occupancy_kernel();
#if defined(__x86_64__) && defined(__GNUC__)
  EXPECT_EQ(kernel, __builtin_cpu_supports("avx2") ? "avx2" : "scalar");
#else
  EXPECT_EQ(kernel, "scalar");
#endif
  RecordProperty("kernel", kernel);
}

TEST(OccupancyDispatch, SameCountsOnOrganisedFramesWithNan) {
  const Eigen::Isometry3d W_T_S = cbostm::test::look_at({0.4, 0.1, 1.2}, {3.0, 0.0, 1.0});
  std::size_t nan = 0;
  const cbostm::Frame f = cbostm::test::render_boxes(corridor(), W_T_S, {}, 21);
  ASSERT_EQ(f.points.size(), 640U * 480U);
  for (const auto& p : f.points) nan += !p.allFinite();
  ASSERT_GT(nan, f.points.size() / 50);  // dropouts and the sky above the wall
  // Areas the size of the door, of the box, of half the frame, turned and not, on several grids.
  struct Case {
    Eigen::Vector3d center, size, rpy;
    cbostm::GridShape grid;
  };
  const std::vector<Case> cases{
      {{2.95, 0.0, 1.0}, {0.4, 1.2, 2.1}, {0, 0, 0}, {7, 5, 10}},
      {{2.95, 0.0, 1.0}, {0.4, 1.2, 2.1}, {0, 0, 8}, {7, 5, 10}},
      {{2.4, 1.0, 0.25}, {0.6, 0.6, 0.6}, {2, -3, 30}, {10, 10, 10}},
      {{2.5, 0.0, 1.0}, {2.0, 6.0, 3.0}, {0, 0, -5}, {1, 1, 1}},
      {{2.5, 0.0, 1.0}, {2.0, 6.0, 3.0}, {1, 2, 3}, {64, 64, 48}},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    cbostm::AreaBox area;
    area.center = cases[k].center;
    area.size = cases[k].size;
    area.rpy_deg = cases[k].rpy;
    const auto ref = cbostm::count_area_occupancy_scalar(f.points, W_T_S, area, cases[k].grid);
    EXPECT_GT(ref.points_in_area, 100U) << "case " << k << " should see part of the scene";
    expect_same(f.points, W_T_S, area, cases[k].grid, "case " + std::to_string(k));
  }
}

// The AVX2 loop takes eight points per step and leaves the rest to the scalar loop: every length
// and every start offset (so loads are not 32-byte aligned) must count the same.
TEST(OccupancyDispatch, SameCountsForEveryLengthAndOffset) {
  const Eigen::Isometry3d W_T_S = cbostm::test::look_at({0.4, 0.1, 1.2}, {3.0, 0.0, 1.0});
  const cbostm::Frame f = cbostm::test::render_boxes(corridor(), W_T_S, {}, 22);
  cbostm::AreaBox area;
  area.center = {2.5, 0.0, 1.0};
  area.size = {2.0, 6.0, 3.0};
  const cbostm::GridShape grid{7, 5, 10};
  const std::size_t row = 240 * 640 + 200;  // mid-frame, where the wall is
  for (std::size_t offset = 0; offset < 8; ++offset)
    for (std::size_t n = 0; n <= 40; ++n) {
      const std::vector<Eigen::Vector3f> part(f.points.begin() + static_cast<long>(row + offset),
                                              f.points.begin() + static_cast<long>(row + offset + n));
      expect_same(part, W_T_S, area, grid, "offset " + std::to_string(offset) + ", " + std::to_string(n) + " points");
    }
}

// Points placed on cell faces (in double, then rounded to float) are where a different rounding
// (an FMA, another order of additions) would move a point to the neighbouring cell; with NaN,
// +-Inf and out-of-box points mixed in.
TEST(OccupancyDispatch, SameCountsOnCellFacesAndNonFinitePoints) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-1e-6, 1e-6);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const cbostm::GridShape grid{7, 5, 10};
  // Face indices from one below the box to its upper faces.
  std::uniform_int_distribution<int> cx(-1, grid.nx), cy(-1, grid.ny), cz(-1, grid.nz);
  std::size_t inside = 0;
  for (int trial = 0; trial < 20; ++trial) {
    cbostm::AreaBox area;
    area.center = {2.0 + 0.1 * trial, -0.3, 0.9};
    area.size = {0.7, 0.5, 1.0};
    area.rpy_deg = {1.5 * trial, -2.0, 11.0 * trial};
    const Eigen::Isometry3d W_T_S = cbostm::pose_from_xyz_rpy_deg({0.2, 0.1, 1.1}, {-90.0 + trial, 0.5, -90.0 + 2 * trial});
    const Eigen::Isometry3d S_T_corner = W_T_S.inverse() * area.W_T_A() * Eigen::Translation3d(-area.size / 2.0);
    const Eigen::Vector3d leaf = area.size.cwiseQuotient(Eigen::Vector3d(grid.nx, grid.ny, grid.nz));
    std::vector<Eigen::Vector3f> points(20000 + static_cast<std::size_t>(trial));
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d c(cx(rng) * leaf.x(), cy(rng) * leaf.y(), cz(rng) * leaf.z());
      points[i] = (S_T_corner * (c + Eigen::Vector3d::Constant(i % 2 == 0 ? 0.0 : jitter(rng)))).cast<float>();
      if (i % 13 == 0) points[i].x() = nan;
      if (i % 29 == 0) points[i].y() = (i % 2 == 0) ? inf : -inf;
    }
    expect_same(points, W_T_S, area, grid, "trial " + std::to_string(trial));
    inside += cbostm::count_area_occupancy_scalar(points, W_T_S, area, grid).points_in_area;
  }
  EXPECT_GT(inside, 20U * 20000U / 4);  // ~40 % of the faces drawn bound a cell of the box
}

}  // namespace
