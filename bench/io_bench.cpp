// read_frame against PCL's typed loader on real frames (every PCD encoding and PLY; ascii PCD and
// PLY are read by our own parsers, PCL's only serve as the yardstick), and write_pcd per encoding.
// Data folder: $CBOSTM_EXTERNAL_DATA, else shared/data/external beside the checkout.
#include <cbostm/io/frame_io.hpp>

#include <benchmark/benchmark.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

fs::path external(const char* rel) {
  const char* env = std::getenv("CBOSTM_EXTERNAL_DATA");
  const fs::path root = env ? fs::path(env) : fs::path(__FILE__).parent_path() / "../../shared/data/external";
  return root / rel;
}

const char* const kOffice = "pcl-test-kinect/office1.pcd";      // 640x480 binary_compressed x y z rgb
const char* const kMosd = "pcl-data-mosd/test/test20.pcd";      // 640x480 binary_compressed label x y z rgba
const char* const kKiwi = "pcl-test-kinect/kiwi_qvga/inputCloud0.pcd";  // 320x240 binary
const char* const kSacPlane = "pcl-test-kinect/sac_plane_test.pcd";      // 10,000 points ascii, normals
const char* const kColorPly = "open3d-rgbd-formats/ply_headers/color.ply";  // 3,017 vertices binary, normals, faces

// office1 (640x480) written as ascii PCD and as ascii / binary PLY, once per run, in the temp
// directory: the real external files in those formats are small.
enum class Made { ascii_pcd, ascii_ply, binary_ply };

fs::path made_file(Made which) {
  // Removed with everything in it when the run ends.
  struct Scratch {
    fs::path path = fs::temp_directory_path() / ("cbostm_io_bench_" + std::to_string(::getpid()));
    Scratch() { fs::create_directories(path); }
    ~Scratch() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Scratch scratch;
  const fs::path& dir = scratch.path;
  const char* names[] = {"office1_ascii.pcd", "office1_ascii.ply", "office1_binary.ply"};
  const fs::path p = dir / names[static_cast<int>(which)];
  if (fs::exists(p) || !fs::exists(external(kOffice))) return p;
  const cbostm::Frame f = cbostm::read_frame(external(kOffice));
  if (which == Made::ascii_pcd) {
    cbostm::write_pcd(p, f, cbostm::PcdEncoding::ascii);
    return p;
  }
  // PLY has no NaN convention worth measuring PCL on: the finite points only.
  std::size_t n = 0;
  for (const auto& q : f.points) n += q.allFinite() ? 1 : 0;
  std::ofstream out(p, std::ios::binary);
  out << "ply\nformat " << (which == Made::ascii_ply ? "ascii" : "binary_little_endian")
      << " 1.0\nelement vertex " << n << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  out.precision(9);
  for (const auto& q : f.points) {
    if (!q.allFinite()) continue;
    if (which == Made::ascii_ply) {
      out << q.x() << ' ' << q.y() << ' ' << q.z() << '\n';
    } else {
      out.write(reinterpret_cast<const char*>(q.data()), 3 * sizeof(float));
    }
  }
  return p;
}

void BM_read_frame(benchmark::State& state, const char* rel) {
  const fs::path p = external(rel);
  if (!fs::exists(p)) return state.SkipWithError("external data not found");
  for (auto _ : state) {
    const cbostm::Frame f = cbostm::read_frame(p);
    if (f.size() != std::size_t{f.width} * f.height || f.size() == 0) return state.SkipWithError("bad read");
    benchmark::DoNotOptimize(f.points.data());
  }
}

void BM_pcl_loadPCDFile_PointXYZ(benchmark::State& state, const char* rel) {
  const fs::path p = external(rel);
  if (!fs::exists(p)) return state.SkipWithError("external data not found");
  for (auto _ : state) {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    if (pcl::io::loadPCDFile(p.string(), cloud) != 0 || cloud.empty()) return state.SkipWithError("bad read");
    benchmark::DoNotOptimize(cloud.data());
  }
}

void BM_read_made(benchmark::State& state, Made which) {
  const fs::path p = made_file(which);
  if (!fs::exists(p)) return state.SkipWithError("external data not found");
  for (auto _ : state) {
    const cbostm::Frame f = cbostm::read_frame(p);
    if (f.size() == 0) return state.SkipWithError("bad read");
    benchmark::DoNotOptimize(f.points.data());
  }
}

// PCL's typed loader for the file's format, as PCL users would call it.
template <typename Load>
void pcl_load(benchmark::State& state, const fs::path& p, Load load) {
  if (!fs::exists(p)) return state.SkipWithError("external data not found");
  for (auto _ : state) {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    if (load(p.string(), cloud) != 0 || cloud.empty()) return state.SkipWithError("bad read");
    benchmark::DoNotOptimize(cloud.data());
  }
}

void BM_pcl_loadPCDFile_made(benchmark::State& state, Made which) {
  pcl_load(state, made_file(which), [](const std::string& s, auto& c) { return pcl::io::loadPCDFile(s, c); });
}

void BM_pcl_loadPLYFile_made(benchmark::State& state, Made which) {
  pcl_load(state, made_file(which), [](const std::string& s, auto& c) { return pcl::io::loadPLYFile(s, c); });
}

void BM_pcl_loadPLYFile_PointXYZ(benchmark::State& state, const char* rel) {
  pcl_load(state, external(rel), [](const std::string& s, auto& c) { return pcl::io::loadPLYFile(s, c); });
}

void BM_write_pcd(benchmark::State& state, cbostm::PcdEncoding encoding) {
  const fs::path src = external(kOffice);
  if (!fs::exists(src)) return state.SkipWithError("external data not found");
  const cbostm::Frame f = cbostm::read_frame(src);
  const fs::path out = fs::temp_directory_path() / ("cbostm_io_bench_" + std::to_string(::getpid()) + ".pcd");
  for (auto _ : state) cbostm::write_pcd(out, f, encoding);
  state.counters["bytes"] = static_cast<double>(fs::file_size(out));
  fs::remove(out);
}

BENCHMARK_CAPTURE(BM_read_frame, office1, kOffice)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_pcl_loadPCDFile_PointXYZ, office1, kOffice)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_read_frame, mosd_test20, kMosd)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_pcl_loadPCDFile_PointXYZ, mosd_test20, kMosd)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_read_frame, kiwi_binary, kKiwi)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_pcl_loadPCDFile_PointXYZ, kiwi_binary, kKiwi)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_read_frame, sac_plane_ascii, kSacPlane)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_pcl_loadPCDFile_PointXYZ, sac_plane_ascii, kSacPlane)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_read_made, office1_ascii_pcd, Made::ascii_pcd)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_pcl_loadPCDFile_made, office1_ascii_pcd, Made::ascii_pcd)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_read_frame, color_ply_binary, kColorPly)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_pcl_loadPLYFile_PointXYZ, color_ply_binary, kColorPly)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_read_made, office1_ascii_ply, Made::ascii_ply)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_pcl_loadPLYFile_made, office1_ascii_ply, Made::ascii_ply)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_read_made, office1_binary_ply, Made::binary_ply)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_pcl_loadPLYFile_made, office1_binary_ply, Made::binary_ply)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_write_pcd, binary_compressed, cbostm::PcdEncoding::binary_compressed)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_write_pcd, binary, cbostm::PcdEncoding::binary)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_write_pcd, ascii, cbostm::PcdEncoding::ascii)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
