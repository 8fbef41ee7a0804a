// project_area gives the pixels an area can be seen in, and counting only those gives exactly the
// counts of the whole frame: over many random areas and poses, both loops, both grids.
#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/projection.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/synth/world.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>

namespace {

using cbostm::AreaBox;
using cbostm::GridShape;
using cbostm::PinholeIntrinsics;
using cbostm::PixelWindow;

PinholeIntrinsics camera_of(const cbostm::synth::SensorModel& s) {
  return {static_cast<std::uint32_t>(s.width), static_cast<std::uint32_t>(s.height), s.fx(), s.fy(), s.cx(), s.cy()};
}

// Frames of three objects of the simulated site, seen from their stops.
const std::vector<cbostm::Frame>& frames() {
  static const std::vector<cbostm::Frame> f = [] {
    std::vector<cbostm::Frame> out;
    std::uint64_t seed = 40;
    for (const char* object : {"door_101", "window_201", "extinguisher_301"}) {
      cbostm::synth::FrameRequest req;
      req.object = object;
      req.label = object[0] == 'd' ? "open_45" : object[0] == 'w' ? "open" : "present";
      req.seed = ++seed;
      out.push_back(cbostm::synth::render_object_frame(req).frame);
    }
    return out;
  }();
  return f;
}

AreaBox area_at(const Eigen::Vector3d& center, const Eigen::Vector3d& size, const Eigen::Vector3d& rpy_deg) {
  AreaBox a;
  a.center = center;
  a.size = size;
  a.rpy_deg = rpy_deg;
  return a;
}

// Where random areas are put, in the sensor frame.
enum class Place { around_a_point, in_front, straddling_the_camera_plane, beside_the_view, behind, beside_and_past_the_plane };

AreaBox random_area(const cbostm::Frame& f, Place place, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto in = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  Eigen::Vector3d c_S = Eigen::Vector3d::Zero();
  Eigen::Vector3d size(in(0.05, 2.0), in(0.05, 2.0), in(0.05, 2.0));
  switch (place) {
    case Place::around_a_point: {  // tight around something seen, so its faces cut through points
      std::uniform_int_distribution<std::size_t> pick(0, f.points.size() - 1);
      std::size_t i = pick(rng);
      while (!f.points[i].allFinite()) i = pick(rng);
      c_S = f.points[i].cast<double>() + Eigen::Vector3d(in(-0.1, 0.1), in(-0.1, 0.1), in(-0.1, 0.1));
      size = Eigen::Vector3d(in(0.02, 0.6), in(0.02, 0.6), in(0.02, 0.6));
      break;
    }
    case Place::in_front:
      c_S = Eigen::Vector3d(in(-3, 3), in(-2, 2), in(0.5, 8));
      break;
    case Place::straddling_the_camera_plane:
      c_S = Eigen::Vector3d(in(-1, 1), in(-1, 1), in(-0.3, 0.3));
      size = Eigen::Vector3d(in(0.8, 4.0), in(0.8, 4.0), in(0.8, 4.0));
      break;
    // Sizes up to 2 m reach up to sqrt(3) m from the centre, whichever way the box is turned.
    case Place::beside_the_view:  // x / z >= 3.27 / 4.73, beyond the 30 deg half field of view
      c_S = Eigen::Vector3d(in(5, 9) * (unit(rng) < 0.5 ? -1 : 1), in(-1, 1), in(2, 3));
      break;
    case Place::behind:
      c_S = Eigen::Vector3d(in(-2, 2), in(-2, 2), in(-6, -1.8));
      break;
    case Place::beside_and_past_the_plane:  // an object beside the robot, cut by the camera plane
      c_S = Eigen::Vector3d(in(3, 9) * (unit(rng) < 0.5 ? -1 : 1), in(-1, 1), in(-0.5, 0.5));
      break;
  }
  return area_at(f.W_T_S * c_S, size, {in(-180, 180), in(-90, 90), in(-180, 180)});
}

GridShape random_grid(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> n(1, 12);
  return {n(rng), n(rng), n(rng)};
}

void expect_same(const cbostm::AreaOccupancy& got, const cbostm::AreaOccupancy& want, const std::string& what) {
  EXPECT_EQ(got.points_in_area, want.points_in_area) << what;
  EXPECT_TRUE(got.counts == want.counts) << what;
}

// The full-frame scalar pass is the reference for every windowed count of one area.
// The half cells by the window of the grown area, `half_w`.
void expect_window_exact(const cbostm::FrameView& view, const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                         const GridShape& grid, const PixelWindow& w, const PixelWindow& half_w,
                         const std::string& what) {
  const auto ref = cbostm::count_area_occupancy_scalar(view, W_T_S, area, grid);
  expect_same(cbostm::count_area_occupancy(view, W_T_S, area, grid, w), ref, what + " (dispatched)");
  expect_same(cbostm::count_area_occupancy_scalar(view, W_T_S, area, grid, w), ref, what + " (scalar)");
  const auto half_ref = cbostm::count_half_cell_occupancy_scalar(view, W_T_S, area, grid);
  EXPECT_TRUE(cbostm::count_half_cell_occupancy(view, W_T_S, area, grid, half_w).counts == half_ref.counts)
      << what << " (half cells, dispatched)";
  EXPECT_TRUE(cbostm::count_half_cell_occupancy_scalar(view, W_T_S, area, grid, half_w).counts == half_ref.counts)
      << what << " (half cells, scalar)";
}

void expect_windows_exact(const cbostm::FrameView& view, const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                          const GridShape& grid, const PinholeIntrinsics& K, const std::string& what) {
  expect_window_exact(view, W_T_S, area, grid, cbostm::project_area(area, W_T_S, K),
                      cbostm::project_half_cell_area(area, grid, W_T_S, K), what);
}

struct Tally {
  std::size_t cases = 0, seen = 0, windowed = 0, whole = 0, empty = 0;
};

void run_random_areas(const PinholeIntrinsics& K, const char* intrinsics, Tally& t) {
  std::mt19937_64 rng(15);
  const Place places[] = {Place::around_a_point, Place::in_front, Place::straddling_the_camera_plane,
                          Place::beside_the_view, Place::behind, Place::beside_and_past_the_plane};
  for (std::size_t fi = 0; fi < frames().size(); ++fi) {
    const cbostm::Frame& f = frames()[fi];
    for (int k = 0; k < 60; ++k) {
      const Place place = places[k % 6];
      const AreaBox area = random_area(f, place, rng);
      const GridShape grid = random_grid(rng);
      const PixelWindow w = cbostm::project_area(area, f.W_T_S, K);
      const std::string what = std::string(intrinsics) + " frame " + std::to_string(fi) + " case " +
                               std::to_string(k) + " window [" + std::to_string(w.u0) + ", " + std::to_string(w.u1) +
                               ") x [" + std::to_string(w.v0) + ", " + std::to_string(w.v1) + ")";
      expect_windows_exact(f, f.W_T_S, area, grid, K, what);
      ++t.cases;
      t.seen += cbostm::count_area_occupancy_scalar(f, f.W_T_S, area, grid).points_in_area > 0;
      if (w.empty()) ++t.empty;
      else if (w.pixels() == f.size()) ++t.whole;
      else ++t.windowed;
      if (place == Place::behind || place == Place::beside_the_view) {
        EXPECT_TRUE(w.empty()) << what;
      }
    }
  }
}

TEST(Projection, WindowsCountExactlyTheWholeFrameWithTheTrueCamera) {
  Tally t;
  run_random_areas(camera_of({}), "true camera", t);
  // The cases must reach every branch: windows that cut the frame, whole frames, empty windows,
  // and areas that hold points.
  EXPECT_GT(t.windowed, t.cases / 4);
  EXPECT_GT(t.whole, t.cases / 20);
  EXPECT_GT(t.empty, t.cases / 5);
  EXPECT_GT(t.seen, t.cases / 5);
  RecordProperty("windowed", static_cast<int>(t.windowed));
  RecordProperty("whole", static_cast<int>(t.whole));
  RecordProperty("empty", static_cast<int>(t.empty));
}

TEST(Projection, WindowsCountExactlyTheWholeFrameWithTheEstimatedCamera) {
  const auto K = cbostm::estimate_intrinsics(frames().front());
  ASSERT_TRUE(K.has_value());
  Tally t;
  run_random_areas(*K, "estimated camera", t);
  EXPECT_GT(t.windowed, t.cases / 4);
}

// The same through a view of a ROS driver's XYZRGB PointCloud2 with padded rows: the windowed rows
// go through the other loads of the AVX2 loop and start at any column.
TEST(Projection, WindowsCountExactlyOverAPaddedStridedView) {
  const cbostm::Frame& f = frames().front();
  const cbostm::PointLayout layout{32, 0, 4, 8};
  const std::size_t row_step = f.width * layout.point_step + 16;
  std::vector<std::byte> data(row_step * f.height, std::byte{0});
  for (std::uint32_t v = 0; v < f.height; ++v)
    for (std::uint32_t u = 0; u < f.width; ++u)
      std::memcpy(data.data() + v * row_step + u * layout.point_step, f.points[v * f.width + u].data(), 12);
  const cbostm::FrameView view(data.data(), f.width, f.height, layout, row_step);
  const PinholeIntrinsics K = camera_of({});
  std::mt19937_64 rng(16);
  for (int k = 0; k < 40; ++k) {
    const AreaBox area = random_area(f, k % 2 ? Place::around_a_point : Place::in_front, rng);
    expect_windows_exact(view, f.W_T_S, area, random_grid(rng), K, "strided case " + std::to_string(k));
  }
}

// The door seen from its stop fills about half the image (the stop frames it, and its area reaches
// out from the wall); the window must stay well short of the whole, over stops and robots.
TEST(Projection, TheDoorAreaIsASmallPartOfTheImage) {
  const cbostm::synth::World world = cbostm::synth::standard_world();
  const cbostm::synth::ObjectSetup& door = world.object("door_101");
  std::size_t largest = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    cbostm::synth::FrameRequest req;
    req.robot = "r" + std::to_string(1 + seed % 3);
    req.seed = seed;
    const cbostm::Frame f = cbostm::synth::render_object_frame(world, req).frame;
    const PixelWindow w = cbostm::project_area(door.area, f.W_T_S, camera_of({}));
    ASSERT_FALSE(w.empty());
    EXPECT_LT(w.pixels(), f.size() * 6 / 10) << "seed " << seed << " [" << w.u0 << ", " << w.u1 << ") x [" << w.v0
                                             << ", " << w.v1 << ")";
    largest = std::max(largest, w.pixels());
    EXPECT_GT(cbostm::count_area_occupancy(f, f.W_T_S, door.area, door.grid).points_in_area, 1000U);
    expect_windows_exact(f, f.W_T_S, door.area, door.grid, camera_of({}), "door seed " + std::to_string(seed));
  }
  RecordProperty("door_window_largest_share_permille", static_cast<int>(1000 * largest / (640 * 480)));
}

TEST(Projection, WindowOfABoxAheadHoldsItsCornersGrownByAPixel) {
  const PinholeIntrinsics K{640, 480, 500.0, 500.0, 319.5, 239.5};
  // A cube 0.2 m across, 2 m ahead, axes along the camera's: corners at x / z = +-0.1 / (2 +- 0.1).
  const AreaBox cube = area_at({0, 0, 2}, {0.2, 0.2, 0.2}, {0, 0, 0});
  const PixelWindow w = cbostm::project_area(cube, Eigen::Isometry3d::Identity(), K);
  const double reach = 500.0 * 0.1 / 1.9;  // 26.3 px either side of the centre
  EXPECT_EQ(w.u0, static_cast<std::uint32_t>(std::floor(319.5 - reach)) - 1);
  EXPECT_EQ(w.u1, static_cast<std::uint32_t>(std::floor(319.5 + reach)) + 2);
  EXPECT_EQ(w.v0, static_cast<std::uint32_t>(std::floor(239.5 - reach)) - 1);
  EXPECT_EQ(w.v1, static_cast<std::uint32_t>(std::floor(239.5 + reach)) + 2);
}

TEST(Projection, BoxesAtTheCameraPlaneBehindItOrBesideTheImage) {
  const PinholeIntrinsics K{640, 480, 500.0, 500.0, 319.5, 239.5};
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  const PixelWindow whole = PixelWindow::whole(640, 480);
  const Eigen::Vector3d cube(0.5, 0.5, 0.5), straight(0, 0, 0);
  // Around the lens: the cut face spans every direction.
  EXPECT_EQ(cbostm::project_area(area_at({0, 0, 0.2}, cube, straight), I, K), whole);
  // Cut by the camera plane 5 m to the right: what is in front is far outside the view.
  EXPECT_TRUE(cbostm::project_area(area_at({5, 0, 0.0}, cube, straight), I, K).empty());
  // Cut by it just right of the lens, reaching into the view: the right of the image to its edge.
  const PixelWindow right = cbostm::project_area(area_at({0.3, 0, 0.0}, cube, straight), I, K);
  EXPECT_EQ(right, (PixelWindow{418, 0, 640, 480}));  // x / z >= 0.05 / 0.25: u >= 419.5, less a pixel
  EXPECT_TRUE(cbostm::project_area(area_at({0, 0, -1}, cube, straight), I, K).empty());   // behind
  EXPECT_TRUE(cbostm::project_area(area_at({0, 0, -0.2499}, cube, straight), I, K).empty());  // just behind the near plane
  EXPECT_TRUE(cbostm::project_area(area_at({3, 0, 1}, cube, straight), I, K).empty());    // right of the view
  EXPECT_TRUE(cbostm::project_area(area_at({0, -3, 1}, cube, straight), I, K).empty());   // above it
  // Partly in the view: clamped to the image.
  const PixelWindow edge = cbostm::project_area(area_at({0.8, 0, 1}, cube, straight), I, K);
  EXPECT_FALSE(edge.empty());
  EXPECT_EQ(edge.u1, 640U);
  // No image, or a pose that is not a number: nothing to project into, or all of it.
  EXPECT_TRUE(cbostm::project_area(area_at({0, 0, 2}, cube, straight), I, PinholeIntrinsics{}).empty());
  Eigen::Isometry3d bad = I;
  bad.translation().x() = std::nan("");
  EXPECT_EQ(cbostm::project_area(area_at({0, 0, 2}, cube, straight), bad, K), whole);
}

TEST(Projection, WindowsAreClampedToTheViewAndIgnoredWithoutAnImage) {
  const cbostm::Frame& f = frames().front();
  const cbostm::synth::World world = cbostm::synth::standard_world();
  const cbostm::synth::ObjectSetup& door = world.object("door_101");
  const auto full = cbostm::count_area_occupancy_scalar(f, f.W_T_S, door.area, door.grid);
  // Past the image's edges: the same as the whole image.
  expect_same(cbostm::count_area_occupancy(f, f.W_T_S, door.area, door.grid, {0, 0, 100000, 100000}), full, "past");
  // Empty: nothing counted.
  const auto none = cbostm::count_area_occupancy(f, f.W_T_S, door.area, door.grid, PixelWindow{});
  EXPECT_EQ(none.points_in_area, 0U);
  EXPECT_EQ(none.counts.size(), door.grid.cells());
  // An unorganised view has no pixels to window: read whole.
  const cbostm::FrameView list(f.points);
  expect_same(cbostm::count_area_occupancy(list, f.W_T_S, door.area, door.grid, PixelWindow{0, 0, 1, 1}), full,
              "unorganised");
}

}  // namespace
