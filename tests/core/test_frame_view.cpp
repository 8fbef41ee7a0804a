// A FrameView reads points where a driver, ROS or PCL left them: every layout must give exactly
// the counts, crops and classifications of the same points packed in a Frame.
#include <cbostm/core/error.hpp>
#include <cbostm/core/frame_view.hpp>
#include <cbostm/core/occupancy.hpp>

#include "test_frames.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

namespace {

using cbostm::test::Box;

cbostm::Frame scene() {
  const std::vector<Box> boxes{{{3.0, -4.0, 0.0}, {3.1, 4.0, 3.0}},
                               {{-1, -4, -0.1}, {4, 4, 0.0}},
                               {{2.9, -0.5, 0.0}, {3.0, 0.5, 2.0}},
                               {{2.2, 0.8, 0.0}, {2.6, 1.2, 0.5}}};
  cbostm::test::Camera cam;
  cam.width = 161;  // odd sizes leave a tail of fewer than eight points in every row
  cam.height = 121;
  cam.fx = cam.fy = 140.0;
  return cbostm::test::render_boxes(boxes, cbostm::test::look_at({0, 0, 1.2}, {3, 0, 1}), cam, 11);
}

// The frame's points copied into `step`-byte points with x, y, z at the given offsets, rows
// padded by `row_pad` bytes; the rest is filled with bytes that read as huge floats.
struct Layout {
  std::size_t step, x, y, z, row_pad;
};

std::vector<std::byte> repack(const cbostm::Frame& f, const Layout& l) {
  const std::size_t row_step = f.width * l.step + l.row_pad;
  std::vector<std::byte> out(row_step * f.height, std::byte{0x7e});
  for (std::uint32_t v = 0; v < f.height; ++v)
    for (std::uint32_t u = 0; u < f.width; ++u) {
      const Eigen::Vector3f& p = f.points[v * f.width + u];
      std::byte* at = out.data() + v * row_step + u * l.step;
      std::memcpy(at + l.x, &p.x(), 4);
      std::memcpy(at + l.y, &p.y(), 4);
      std::memcpy(at + l.z, &p.z(), 4);
    }
  return out;
}

void expect_same_counts(const cbostm::AreaOccupancy& a, const cbostm::AreaOccupancy& b, const std::string& what) {
  EXPECT_EQ(a.points_in_area, b.points_in_area) << what;
  EXPECT_EQ(a.counts, b.counts) << what;
}

TEST(FrameView, EveryLayoutCountsWhatTheFrameCounts) {
  const cbostm::Frame f = scene();
  const cbostm::AreaBox area{{2.8, 0.0, 1.0}, {1.0, 2.0, 2.2}};
  const cbostm::GridShape grid{5, 10, 11};
  const auto packed = cbostm::count_area_occupancy(f, f.W_T_S, area, grid);
  ASSERT_GT(packed.points_in_area, 500U);
  const std::vector<Layout> layouts{{12, 0, 4, 8, 0},    // packed, as a Frame
                                    {16, 0, 4, 8, 0},    // pcl::PointXYZ, a ROS depth driver's XYZ
                                    {32, 0, 4, 8, 16},   // pcl::PointXYZRGB-like, padded rows
                                    {24, 4, 8, 12, 0},   // x y z behind a field, w in the point
                                    {32, 12, 16, 4, 0},  // PointCloud2, fields rgb z _ x y
                                    {32, 12, 16, 4, 16}, // ... with padded rows
                                    {20, 8, 0, 16, 3}};  // odd step, y first, unaligned rows
  for (const Layout& l : layouts) {
    const auto bytes = repack(f, l);
    const cbostm::FrameView view(bytes.data(), f.width, f.height, {l.step, l.x, l.y, l.z},
                                 f.width * l.step + l.row_pad);
    const std::string what = "step " + std::to_string(l.step) + " pad " + std::to_string(l.row_pad);
    EXPECT_EQ(view.packed(), l.step == 12 && l.x == 0) << what;
    EXPECT_EQ(view.contiguous(), l.row_pad == 0) << what;
    expect_same_counts(cbostm::count_area_occupancy(view, f.W_T_S, area, grid), packed, what);
    expect_same_counts(cbostm::count_area_occupancy_scalar(view, f.W_T_S, area, grid), packed, what + " scalar");
    const auto half = cbostm::count_half_cell_occupancy(view, f.W_T_S, area, grid);
    const auto half_ref = cbostm::count_half_cell_occupancy(f, f.W_T_S, area, grid);
    EXPECT_EQ(half.counts, half_ref.counts) << what;
    EXPECT_EQ(cbostm::crop_to_area(view, f.W_T_S, area), cbostm::crop_to_area(f, f.W_T_S, area)) << what;
    for (std::size_t i = 0; i < f.size(); i += 997) {
      const Eigen::Vector3f p = view.point(i);
      EXPECT_TRUE(p.isApprox(f.points[i]) || (!p.allFinite() && !f.points[i].allFinite())) << what << " point " << i;
    }
  }
}

TEST(FrameView, AFrameIsAViewOfItself) {
  cbostm::Frame f = scene();
  f.source = "scene.pcd";
  const cbostm::FrameView view(f);
  EXPECT_TRUE(view.packed());
  EXPECT_EQ(view.width(), f.width);
  EXPECT_EQ(view.height(), f.height);
  ASSERT_TRUE(view.W_T_S.has_value());
  EXPECT_TRUE(view.W_T_S->isApprox(f.W_T_S));
  EXPECT_EQ(view.source, "scene.pcd");
  const cbostm::Frame back = cbostm::to_frame(view);
  ASSERT_EQ(back.points.size(), f.points.size());
  EXPECT_EQ(0, std::memcmp(back.points.data(), f.points.data(), f.points.size() * sizeof(Eigen::Vector3f)));
}

TEST(FrameView, RefusesALayoutThatDoesNotFit) {
  float xyz[3] = {1, 2, 3};
  EXPECT_THROW(cbostm::FrameView(xyz, 1, 1, {12, 0, 4, 9}), cbostm::Error);   // z runs past the point
  EXPECT_THROW(cbostm::FrameView(xyz, 2, 1, {12, 0, 4, 8}, 20), cbostm::Error);  // row shorter than its points
  EXPECT_THROW(cbostm::FrameView(nullptr, 2, 2, {12, 0, 4, 8}), cbostm::Error);
  EXPECT_NO_THROW(cbostm::FrameView(nullptr, 0, 1, {12, 0, 4, 8}));
}

}  // namespace
