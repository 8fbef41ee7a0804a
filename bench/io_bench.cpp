// read_frame against PCL's typed loader on real frames, and write_pcd per encoding.
// Data folder: $CBOSTM_EXTERNAL_DATA, else shared/data/external beside the checkout.
#include <cbostm/io/frame_io.hpp>

#include <benchmark/benchmark.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cstdlib>
#include <filesystem>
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
BENCHMARK_CAPTURE(BM_write_pcd, binary_compressed, cbostm::PcdEncoding::binary_compressed)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_write_pcd, binary, cbostm::PcdEncoding::binary)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_write_pcd, ascii, cbostm::PcdEncoding::ascii)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
