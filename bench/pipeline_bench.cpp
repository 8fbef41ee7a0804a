// The per-frame work of cbostm against the same work done the PCL way, on one simulated 640x480
// frame, in one binary and one run, so the ratios are measured on one machine at one time.
//
//   read_once          the limit: read every point once (sum of coordinates), nothing else
//   cbostm_signature   register + crop + voxelise + signature in one pass (count_area_occupancy,
//                      the loop chosen for this CPU; its label names it)
//   cbostm_signature_scalar  the same with the portable one-point-at-a-time loop
//   cbostm_signature_window  the same over only the pixels the door's area projects to: estimate the
//                      camera from the frame, project the area, count the window (exactly the
//                      same counts)
//   cbostm_signature_window_half_cells  the shift search's half-cell count of the door that way
//                      (the grown area's window) and its nine signatures
//   cbostm_signature_window_6  all six objects of the site from one frame that way: one estimate,
//                      six windows
//   estimate_intrinsics  the camera estimate alone
//   octomap_insert_frame  OctoMap's OcTree::insertPointCloud of the same frame in the world frame
//                      (ray casting from the sensor origin, max range 8 m): the known way to get
//                      free space, at the door cell's finest edge (0.186 m) and at 0.05 m
//   cbostm_classify    the whole classify of one object (SiteClassifier::classify, only = door)
//   cbostm_classify_6  classify of all six objects of the site from one frame
//   cbostm_register    registration of the frame to the door's static surroundings (issue 16)
//   cbostm_register_classify  the same, then classify at the corrected pose
//   cbostm_inspect     the one-frame API on the owning Frame (Inspector::inspect, only = door)
//   cbostm_inspect_view_pcl       the same from a FrameView over pcl::PointCloud<PointXYZ>'s memory
//   cbostm_inspect_view_xyzrgb    ... over a ROS depth driver's XYZRGB PointCloud2 (32-byte points:
//                                 x y z at 0, 4, 8, rgb at 16)
//   cbostm_inspect_view_shuffled  ... over a PointCloud2 with its fields out of order (rgb z _ x y)
//                                 and 16 bytes of padding after every row: the gather loop
//   read_once_pcl      the limit for a PCL cloud: read every point of it once
//   lazy_rows          an alternative inner loop for the same signature (see below)
//   pcl_*              transformPointCloud / CropBox / VoxelGrid, then the same bits and matching
//
// Every PCL variant checks that its occupied bits equal ours and stops with an error otherwise.
#include <cbostm/inspector.hpp>
#include <cbostm/match/classifier.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/projection.hpp>
#include <cbostm/match/recorder.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/synth/world.hpp>
#include <cbostm/match/template_store.hpp>
#include <cbostm/pose/static_registration.hpp>

#include <benchmark/benchmark.h>
#include <pcl/common/transforms.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#ifdef CBOSTM_HAVE_OCTOMAP
#include <octomap/OcTree.h>
#endif

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using cbostm::synth::FrameRequest;
using cbostm::synth::Split;

const char* const kObject = "door_101";

// One simulated site: the standard world, its site file, two templates per label of every object,
// and the test frame of a closed door that all benchmarks read.
struct Fixture {
  fs::path dir;
  cbostm::Site site;
  std::unique_ptr<cbostm::TemplateStore> store;
  std::unique_ptr<cbostm::SiteClassifier> classifier;
  std::unique_ptr<cbostm::Inspector> inspector;
  std::unique_ptr<cbostm::StaticRegistration> registration;  // the door's static surroundings
  cbostm::Frame frame;
  pcl::PointCloud<pcl::PointXYZ> cloud;  // the same frame as a PCL user holds it
  std::vector<std::byte> xyzrgb;         // and as the data of PointCloud2 messages
  std::vector<std::byte> shuffled;
  std::size_t nan_points = 0;

  Fixture() {
    dir = fs::temp_directory_path() / ("cbostm_pipeline_bench_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const cbostm::synth::World world = cbostm::synth::standard_world();
    std::ofstream(dir / "site.yaml") << cbostm::synth::site_yaml(world);
    site = cbostm::load_site(dir / "site.yaml");
    store = std::make_unique<cbostm::TemplateStore>(dir / "templates");
    std::uint64_t seed = 100;
    cbostm::StaticReferenceBuilder surroundings(site.object(kObject).area);
    for (const auto& o : site.objects)
      for (const auto& label : o.labels) {
        if (label == "obstructed") continue;  // inferred by elimination, never recorded
        for (int k = 0; k < 2; ++k) {
          FrameRequest req;
          req.object = o.id;
          req.label = label;
          req.seed = ++seed;
          req.split = Split::train;
          const auto f = cbostm::synth::render_object_frame(world, req);
          (void)store->add(cbostm::record_template(f.frame, f.frame.W_T_S, o, label, "r1", "2026-12-12T00:00:00Z"));
          if (o.id == kObject) surroundings.add(f.frame, f.frame.W_T_S);
        }
      }
    registration = std::make_unique<cbostm::StaticRegistration>(site.object(kObject).area, surroundings.build());
    classifier = std::make_unique<cbostm::SiteClassifier>(site, *store);
    inspector = std::make_unique<cbostm::Inspector>(site, *store);
    FrameRequest req;
    req.object = kObject;
    req.label = "closed";
    req.seed = 7;
    frame = cbostm::synth::render_object_frame(world, req).frame;
    cloud.width = frame.width;
    cloud.height = frame.height;
    cloud.is_dense = false;
    cloud.resize(frame.size());
    for (std::size_t i = 0; i < frame.size(); ++i) {
      const auto& p = frame.points[i];
      cloud[i] = pcl::PointXYZ(p.x(), p.y(), p.z());
      if (!p.allFinite()) ++nan_points;
    }
    xyzrgb = repack(kXyzrgb);
    shuffled = repack(kShuffled);
  }
  ~Fixture() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  [[nodiscard]] const cbostm::ObjectSpec& object() const { return site.object(kObject); }

  // A PointCloud2 layout: point step, x/y/z offsets, bytes of padding after each row.
  struct Layout {
    cbostm::PointLayout point;
    std::size_t row_pad;
  };
  static constexpr Layout kXyzrgb{{32, 0, 4, 8}, 0};
  static constexpr Layout kShuffled{{32, 12, 16, 4}, 16};
  [[nodiscard]] std::vector<std::byte> repack(const Layout& l) const {
    const std::size_t row_step = frame.width * l.point.point_step + l.row_pad;
    std::vector<std::byte> out(row_step * frame.height, std::byte{0x7f});
    for (std::uint32_t v = 0; v < frame.height; ++v)
      for (std::uint32_t u = 0; u < frame.width; ++u) {
        const Eigen::Vector3f& p = frame.points[v * frame.width + u];
        std::byte* at = out.data() + v * row_step + u * l.point.point_step;
        std::memcpy(at + l.point.x_offset, &p.x(), 4);
        std::memcpy(at + l.point.y_offset, &p.y(), 4);
        std::memcpy(at + l.point.z_offset, &p.z(), 4);
      }
    return out;
  }
  [[nodiscard]] cbostm::FrameView view_of(const std::vector<std::byte>& data, const Layout& l) const {
    return {data.data(), frame.width, frame.height, l.point, frame.width * l.point.point_step + l.row_pad};
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void frame_counters(benchmark::State& state, const Fixture& f) {
  state.counters["points"] = static_cast<double>(f.frame.size());
  state.counters["nan_share"] = static_cast<double>(f.nan_points) / static_cast<double>(f.frame.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * f.frame.size()));
}

// The box corner frame C (origin at the area's minimum corner, axes along its edges), which is
// where PCL's origin-aligned VoxelGrid must be for its cells to be ours.
Eigen::Isometry3d W_T_C(const cbostm::AreaBox& area) {
  Eigen::Isometry3d T = area.W_T_A();
  T.translate(-area.size / 2.0);
  return T;
}

// Bits of the PCL way: a voxel is occupied when it has a centroid, i.e. min_points points.
cbostm::Signature bits_from_centroids(const pcl::PointCloud<pcl::PointXYZ>& centroids, const cbostm::ObjectSpec& o) {
  cbostm::Signature s(o.grid.cells());
  const Eigen::Vector3d leaf = o.area.size.cwiseQuotient(Eigen::Vector3d(o.grid.nx, o.grid.ny, o.grid.nz));
  for (const auto& c : centroids) {
    const int x = static_cast<int>(std::floor(c.x / leaf.x()));
    const int y = static_cast<int>(std::floor(c.y / leaf.y()));
    const int z = static_cast<int>(std::floor(c.z / leaf.z()));
    if (x >= 0 && x < o.grid.nx && y >= 0 && y < o.grid.ny && z >= 0 && z < o.grid.nz) s.set(o.grid.index(x, y, z));
  }
  return s;
}

pcl::VoxelGrid<pcl::PointXYZ> voxel_grid(const cbostm::ObjectSpec& o) {
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  const Eigen::Vector3d leaf = o.area.size.cwiseQuotient(Eigen::Vector3d(o.grid.nx, o.grid.ny, o.grid.nz));
  vg.setLeafSize(static_cast<float>(leaf.x()), static_cast<float>(leaf.y()), static_cast<float>(leaf.z()));
  vg.setMinimumPointsNumberPerVoxel(o.min_points);
  return vg;
}

// PCL way 1: move the whole frame into C, crop to the box, voxelise.
cbostm::Signature pcl_transform_crop_voxel(const pcl::PointCloud<pcl::PointXYZ>& cloud, const cbostm::ObjectSpec& o,
                                           const Eigen::Isometry3d& W_T_S) {
  const Eigen::Affine3f C_T_S((W_T_C(o.area).inverse() * W_T_S).matrix().cast<float>());
  auto moved = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::transformPointCloud(cloud, *moved, C_T_S);
  auto cropped = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::CropBox<pcl::PointXYZ> crop;
  crop.setMin(Eigen::Vector4f(0, 0, 0, 1));
  crop.setMax(Eigen::Vector4f(static_cast<float>(o.area.size.x()), static_cast<float>(o.area.size.y()),
                              static_cast<float>(o.area.size.z()), 1));
  crop.setInputCloud(moved);
  crop.filter(*cropped);
  pcl::PointCloud<pcl::PointXYZ> centroids;
  auto vg = voxel_grid(o);
  vg.setInputCloud(cropped);
  vg.filter(centroids);
  return bits_from_centroids(centroids, o);
}

// PCL way 2: CropBox with its own transform on the sensor cloud (no full copy), then move only the
// cropped points and voxelise.
cbostm::Signature pcl_cropbox_transform_voxel(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                                              const cbostm::ObjectSpec& o, const Eigen::Isometry3d& W_T_S) {
  const Eigen::Affine3f C_T_S((W_T_C(o.area).inverse() * W_T_S).matrix().cast<float>());
  pcl::CropBox<pcl::PointXYZ> crop;
  crop.setMin(Eigen::Vector4f(0, 0, 0, 1));
  crop.setMax(Eigen::Vector4f(static_cast<float>(o.area.size.x()), static_cast<float>(o.area.size.y()),
                              static_cast<float>(o.area.size.z()), 1));
  crop.setTransform(C_T_S);
  crop.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointXYZ> cropped_S;
  crop.filter(cropped_S);
  auto cropped = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::transformPointCloud(cropped_S, *cropped, C_T_S);
  pcl::PointCloud<pcl::PointXYZ> centroids;
  auto vg = voxel_grid(o);
  vg.setInputCloud(cropped);
  vg.filter(centroids);
  return bits_from_centroids(centroids, o);
}

cbostm::Signature our_bits(const Fixture& f) {
  const auto& o = f.object();
  const auto occ = cbostm::count_area_occupancy(f.frame.points, f.frame.W_T_S, o.area, o.grid);
  return cbostm::signature_from_counts(occ.counts, o.min_points);
}

// Both ways must give the same voxels; a point exactly on a cell face may round either way in
// float, so up to one bit may differ and is reported.
bool check_same_bits(benchmark::State& state, const cbostm::Signature& ours, const cbostm::Signature& theirs) {
  const std::size_t differ = ours.size() - cbostm::agreeing_bits(ours, theirs);
  state.counters["occupied"] = static_cast<double>(ours.count());
  state.counters["bits_differ"] = static_cast<double>(differ);
  if (differ > 1 || ours.count() == 0) {
    state.SkipWithError(("PCL occupancy disagrees with cbostm: " + std::to_string(differ) + " bits").c_str());
    return false;
  }
  return true;
}

// An alternative inner loop, to show where the library's pass could go (src/occupancy.cpp is the
// one that counts): each row of the cell mapping is computed only when the rows before it kept the
// point, so most of the frame, outside the box on the first axis, costs one dot product.
std::size_t lazy_rows_counts(const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& W_T_S,
                             const cbostm::ObjectSpec& o, std::vector<std::uint32_t>& counts) {
  const Eigen::Isometry3d C_T_S = W_T_C(o.area).inverse() * W_T_S;
  const Eigen::Vector3d cells(o.grid.nx, o.grid.ny, o.grid.nz);
  const Eigen::Vector3d scale = cells.cwiseQuotient(o.area.size);
  const Eigen::Matrix3f R = (scale.asDiagonal() * C_T_S.linear()).cast<float>();
  const Eigen::Vector3f t = (scale.asDiagonal() * C_T_S.translation()).cast<float>();
  const Eigen::Vector3f n = cells.cast<float>();
  counts.assign(o.grid.cells(), 0);
  std::size_t in = 0;
  for (const Eigen::Vector3f& p : points) {
    const float x = R.row(0).dot(p) + t.x();
    if (!(x >= 0.0F && x < n.x())) continue;  // NaN fails here too
    const float y = R.row(1).dot(p) + t.y();
    if (!(y >= 0.0F && y < n.y())) continue;
    const float z = R.row(2).dot(p) + t.z();
    if (!(z >= 0.0F && z < n.z())) continue;
    ++counts[o.grid.index(static_cast<int>(x), static_cast<int>(y), static_cast<int>(z))];
    ++in;
  }
  return in;
}

void BM_lazy_rows_signature(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto& o = f.object();
  std::vector<std::uint32_t> counts;
  (void)lazy_rows_counts(f.frame.points, f.frame.W_T_S, o, counts);
  if (!check_same_bits(state, our_bits(f), cbostm::signature_from_counts(counts, o.min_points))) return;
  for (auto _ : state) {
    benchmark::DoNotOptimize(lazy_rows_counts(f.frame.points, f.frame.W_T_S, o, counts));
    auto s = cbostm::signature_from_counts(counts, o.min_points);
    benchmark::DoNotOptimize(s);
  }
  frame_counters(state, f);
}

void BM_read_once(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (const auto& p : f.frame.points) sum += p;  // NaN poisons the sum, but every point is read
    benchmark::DoNotOptimize(sum);
  }
  frame_counters(state, f);
}

void BM_read_once_pcl(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (const auto& p : f.cloud.points) sum += p.getVector3fMap();
    benchmark::DoNotOptimize(sum);
  }
  frame_counters(state, f);
}

// The dispatched loop must count exactly what the portable one counts, cell by cell.
bool check_same_counts(benchmark::State& state, const Fixture& f) {
  const auto& o = f.object();
  const auto fast = cbostm::count_area_occupancy(f.frame.points, f.frame.W_T_S, o.area, o.grid);
  const auto ref = cbostm::count_area_occupancy_scalar(f.frame.points, f.frame.W_T_S, o.area, o.grid);
  if (fast.counts != ref.counts || fast.points_in_area != ref.points_in_area) {
    state.SkipWithError((std::string(cbostm::occupancy_kernel()) + " loop counts differ from the scalar loop").c_str());
    return false;
  }
  return true;
}

void BM_cbostm_signature(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto& o = f.object();
  if (!check_same_counts(state, f)) return;
  for (auto _ : state) {
    const auto occ = cbostm::count_area_occupancy(f.frame.points, f.frame.W_T_S, o.area, o.grid);
    auto s = cbostm::signature_from_counts(occ.counts, o.min_points);
    benchmark::DoNotOptimize(s);
  }
  state.SetLabel(cbostm::occupancy_kernel());
  state.counters["occupied"] = static_cast<double>(our_bits(f).count());
  frame_counters(state, f);
}

void BM_cbostm_signature_scalar(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto& o = f.object();
  for (auto _ : state) {
    const auto occ = cbostm::count_area_occupancy_scalar(f.frame.points, f.frame.W_T_S, o.area, o.grid);
    auto s = cbostm::signature_from_counts(occ.counts, o.min_points);
    benchmark::DoNotOptimize(s);
  }
  frame_counters(state, f);
}

// The camera the windows are projected with: estimated from the frame itself, as a robot without
// intrinsics in its site entry would.
std::optional<cbostm::PinholeIntrinsics> frame_camera(benchmark::State& state, const Fixture& f) {
  const auto K = cbostm::estimate_intrinsics(f.frame);
  if (!K) state.SkipWithError("estimate_intrinsics refused the simulated frame");
  return K;
}

// The window of `o` in the frame by the camera estimated from it; the whole image without one.
cbostm::PixelWindow window_of(const Fixture& f, const cbostm::ObjectSpec& o,
                              const std::optional<cbostm::PinholeIntrinsics>& K) {
  return K ? cbostm::project_area(o.area, f.frame.W_T_S, *K) : cbostm::PixelWindow::whole(f.frame.width, f.frame.height);
}

// The windowed count must be the full pass, cell by cell.
bool check_window_counts(benchmark::State& state, const Fixture& f, const cbostm::ObjectSpec& o,
                         const cbostm::PixelWindow& w) {
  const auto windowed = cbostm::count_area_occupancy(f.frame, f.frame.W_T_S, o.area, o.grid, w);
  const auto full = cbostm::count_area_occupancy_scalar(f.frame, f.frame.W_T_S, o.area, o.grid);
  if (windowed.counts != full.counts || windowed.points_in_area != full.points_in_area) {
    state.SkipWithError(("windowed counts of " + o.id + " differ from the full pass").c_str());
    return false;
  }
  return true;
}

void BM_cbostm_signature_window(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto& o = f.object();
  const auto K0 = frame_camera(state, f);
  if (!K0 || !check_window_counts(state, f, o, window_of(f, o, K0))) return;
  for (auto _ : state) {
    const cbostm::PixelWindow w = window_of(f, o, cbostm::estimate_intrinsics(f.frame));
    const auto occ = cbostm::count_area_occupancy(f.frame, f.frame.W_T_S, o.area, o.grid, w);
    auto s = cbostm::signature_from_counts(occ.counts, o.min_points);
    benchmark::DoNotOptimize(s);
  }
  state.SetLabel(cbostm::occupancy_kernel());
  state.counters["window_share"] =
      static_cast<double>(window_of(f, o, K0).pixels()) / static_cast<double>(f.frame.size());
  frame_counters(state, f);
}

void BM_cbostm_signature_window_half_cells(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto& o = f.object();
  const auto K0 = frame_camera(state, f);
  if (!K0) return;
  const auto full = cbostm::count_half_cell_occupancy_scalar(f.frame, f.frame.W_T_S, o.area, o.grid);
  const cbostm::PixelWindow w0 = cbostm::project_half_cell_area(o.area, o.grid, f.frame.W_T_S, *K0);
  if (cbostm::count_half_cell_occupancy(f.frame, f.frame.W_T_S, o.area, o.grid, w0).counts != full.counts)
    return state.SkipWithError("windowed half-cell counts differ from the full pass");
  for (auto _ : state) {
    const auto K = cbostm::estimate_intrinsics(f.frame);
    const cbostm::PixelWindow w = K ? cbostm::project_half_cell_area(o.area, o.grid, f.frame.W_T_S, *K)
                                    : cbostm::PixelWindow::whole(f.frame.width, f.frame.height);
    const auto half = cbostm::count_half_cell_occupancy(f.frame, f.frame.W_T_S, o.area, o.grid, w);
    auto s = cbostm::shifted_signatures(half, o.min_points);
    benchmark::DoNotOptimize(s);
  }
  state.SetLabel(cbostm::occupancy_kernel());
  state.counters["window_share"] = static_cast<double>(w0.pixels()) / static_cast<double>(f.frame.size());
  frame_counters(state, f);
}

void BM_cbostm_signature_window_6(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto K0 = frame_camera(state, f);
  if (!K0) return;
  std::size_t pixels = 0, in_view = 0;
  for (const auto& o : f.site.objects) {
    const cbostm::PixelWindow w = window_of(f, o, K0);
    if (!check_window_counts(state, f, o, w)) return;
    pixels += w.pixels();
    in_view += !w.empty();
  }
  for (auto _ : state) {
    const auto K = cbostm::estimate_intrinsics(f.frame);
    for (const auto& o : f.site.objects) {
      const auto occ = cbostm::count_area_occupancy(f.frame, f.frame.W_T_S, o.area, o.grid, window_of(f, o, K));
      auto s = cbostm::signature_from_counts(occ.counts, o.min_points);
      benchmark::DoNotOptimize(s);
    }
  }
  state.SetLabel(cbostm::occupancy_kernel());
  state.counters["objects"] = static_cast<double>(f.site.objects.size());
  state.counters["windows_not_empty"] = static_cast<double>(in_view);
  state.counters["window_share"] = static_cast<double>(pixels) / static_cast<double>(f.frame.size());
  frame_counters(state, f);
}

void BM_estimate_intrinsics(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) {
    auto K = cbostm::estimate_intrinsics(f.frame);
    benchmark::DoNotOptimize(K);
  }
}

#ifdef CBOSTM_HAVE_OCTOMAP
// OctoMap's way to free space: every finite point of the frame, in the world frame, inserted by
// ray casting from the sensor origin into a new tree (one frame, as a robot's first look).
// resolution 0: the finest edge of the door's cell.
void BM_octomap_insert_frame(benchmark::State& state, double resolution) {
  const Fixture& f = fixture();
  const auto& o = f.object();
  if (resolution <= 0.0)
    resolution = o.area.size.cwiseQuotient(Eigen::Vector3d(o.grid.nx, o.grid.ny, o.grid.nz)).minCoeff();
  const Eigen::Isometry3f W_T_S = f.frame.W_T_S.cast<float>();
  const Eigen::Vector3f origin = W_T_S.translation();
  std::size_t leaves = 0;
  for (auto _ : state) {
    octomap::Pointcloud scan;
    scan.reserve(f.frame.size());
    for (const auto& p : f.frame.points)
      if (p.allFinite()) {
        const Eigen::Vector3f w = W_T_S * p;
        scan.push_back(w.x(), w.y(), w.z());
      }
    octomap::OcTree tree(resolution);
    tree.insertPointCloud(scan, octomap::point3d(origin.x(), origin.y(), origin.z()), 8.0);
    leaves = tree.getNumLeafNodes();
    benchmark::DoNotOptimize(leaves);
  }
  state.counters["resolution_m"] = resolution;
  state.counters["leaves"] = static_cast<double>(leaves);
  frame_counters(state, f);
}
#endif

void BM_cbostm_classify(benchmark::State& state) {
  Fixture& f = fixture();
  std::string label;
  for (auto _ : state) {
    const auto c = f.classifier->classify(f.frame, f.frame.W_T_S, std::string(kObject));
    label = c.front().label;
    benchmark::DoNotOptimize(label);
  }
  if (label != "closed") return state.SkipWithError(("classified the closed door as " + label).c_str());
  state.SetLabel(cbostm::occupancy_kernel());
  frame_counters(state, f);
}

// Registration to the door's static surroundings (docs/registration.md) alone, and followed by the
// classify at the corrected pose: the cost of issue 16's correction beside cbostm_classify.
void BM_cbostm_register(benchmark::State& state) {
  Fixture& f = fixture();
  bool applied = false;
  for (auto _ : state) {
    const cbostm::FrameRegistration r = f.registration->register_frame(f.frame, f.frame.W_T_S, nullptr);
    applied = r.applied;
    benchmark::DoNotOptimize(applied);
  }
  if (!applied) return state.SkipWithError("the door's frame was not registered");
  frame_counters(state, f);
}

void BM_cbostm_register_classify(benchmark::State& state) {
  Fixture& f = fixture();
  std::string label;
  for (auto _ : state) {
    const cbostm::FrameRegistration r = f.registration->register_frame(f.frame, f.frame.W_T_S, nullptr);
    const auto c = f.classifier->classify(f.frame, r.W_T_S, std::string(kObject));
    label = c.front().label;
    benchmark::DoNotOptimize(label);
  }
  if (label != "closed") return state.SkipWithError(("classified the closed door as " + label).c_str());
  frame_counters(state, f);
}

void BM_cbostm_classify_6(benchmark::State& state) {
  Fixture& f = fixture();
  std::size_t seen = 0;
  for (auto _ : state) {
    const auto all = f.classifier->classify(f.frame, f.frame.W_T_S);
    seen = all.size();
    benchmark::DoNotOptimize(seen);
  }
  state.counters["objects"] = static_cast<double>(f.site.objects.size());
  state.counters["in_view"] = static_cast<double>(seen);
  frame_counters(state, f);
}

// The one-frame API on `view`, which must read as the closed door it shows.
void inspect_door(benchmark::State& state, const cbostm::FrameView& view) {
  Fixture& f = fixture();
  cbostm::InspectOptions only;
  only.object = kObject;
  std::string label;
  for (auto _ : state) {
    const auto r = f.inspector->inspect(view, f.frame.W_T_S, only);
    label = r.objects.front().label;
    benchmark::DoNotOptimize(label);
  }
  if (label != "closed") return state.SkipWithError(("inspected the closed door as " + label).c_str());
  state.SetLabel(cbostm::occupancy_kernel());
  frame_counters(state, f);
}

void BM_cbostm_inspect(benchmark::State& state) { inspect_door(state, fixture().frame); }

void BM_cbostm_inspect_view_pcl(benchmark::State& state) {
  const Fixture& f = fixture();
  inspect_door(state, cbostm::FrameView(f.cloud.points.data(), f.cloud.width, f.cloud.height,
                                        {sizeof(pcl::PointXYZ), 0, 4, 8}));
}

void BM_cbostm_inspect_view_xyzrgb(benchmark::State& state) {
  const Fixture& f = fixture();
  inspect_door(state, f.view_of(f.xyzrgb, Fixture::kXyzrgb));
}

void BM_cbostm_inspect_view_shuffled(benchmark::State& state) {
  const Fixture& f = fixture();
  inspect_door(state, f.view_of(f.shuffled, Fixture::kShuffled));
}

void BM_pcl_transform_crop_voxel(benchmark::State& state) {
  const Fixture& f = fixture();
  if (!check_same_bits(state, our_bits(f), pcl_transform_crop_voxel(f.cloud, f.object(), f.frame.W_T_S))) return;
  for (auto _ : state) {
    auto s = pcl_transform_crop_voxel(f.cloud, f.object(), f.frame.W_T_S);
    benchmark::DoNotOptimize(s);
  }
  frame_counters(state, f);
}

void BM_pcl_cropbox_transform_voxel(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto cloud = std::make_shared<const pcl::PointCloud<pcl::PointXYZ>>(f.cloud);
  if (!check_same_bits(state, our_bits(f), pcl_cropbox_transform_voxel(cloud, f.object(), f.frame.W_T_S))) return;
  for (auto _ : state) {
    auto s = pcl_cropbox_transform_voxel(cloud, f.object(), f.frame.W_T_S);
    benchmark::DoNotOptimize(s);
  }
  frame_counters(state, f);
}

// The whole classify of one object with PCL doing the preprocessing: what a PCL user would run.
void BM_pcl_classify(benchmark::State& state) {
  Fixture& f = fixture();
  const auto& o = f.object();
  const auto templates = f.store->for_object(o.id);
  const cbostm::LabelThresholds thresholds = f.classifier->thresholds(o.id);
  std::string label;
  for (auto _ : state) {
    const auto s = pcl_transform_crop_voxel(f.cloud, o, f.frame.W_T_S);
    label = cbostm::classify_signature(s, s.count(), o, templates, thresholds).label;
    benchmark::DoNotOptimize(label);
  }
  if (label != "closed") return state.SkipWithError(("classified the closed door as " + label).c_str());
  frame_counters(state, f);
}

BENCHMARK(BM_read_once)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_signature)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_signature_scalar)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_signature_window)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_signature_window_half_cells)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_signature_window_6)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_estimate_intrinsics)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_lazy_rows_signature)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_classify)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_classify_6)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_register)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_register_classify)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_inspect)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_inspect_view_pcl)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_inspect_view_xyzrgb)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cbostm_inspect_view_shuffled)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_read_once_pcl)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_pcl_transform_crop_voxel)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_pcl_cropbox_transform_voxel)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_pcl_classify)->Unit(benchmark::kMicrosecond);
#ifdef CBOSTM_HAVE_OCTOMAP
BENCHMARK_CAPTURE(BM_octomap_insert_frame, door_cell, 0.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_octomap_insert_frame, 5cm, 0.05)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

BENCHMARK_MAIN();
