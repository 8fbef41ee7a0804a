// Writes the seed corpus of fuzz_bag: make_bag_seeds DIR (tests/fuzz/corpus/bag). Tiny bags with
// rosbag_storage's own writer, holding what BagReader reads: PointCloud2 (organised and padded;
// float64 big-endian), a depth Image and a compressedDepth image with their CameraInfo, /tf and
// /tf_static. Deterministic. (ROS pads a bag's header record to 4 KB and stores each message
// definition twice, so even these are 14-40 KB: tools/fuzz.sh gives fuzz_bag a larger -max_len.)
#include "bag_test_util.hpp"
#include "bag_writer.hpp"

#include <cbostm/io/depth_image.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

namespace {

using cbostm::test::stamp;

cbostm::Frame small_cloud(std::uint32_t width, std::uint32_t height) {
  cbostm::Frame f;
  f.width = width;
  f.height = height;
  for (std::uint32_t i = 0; i < width * height; ++i)
    f.points.emplace_back(0.01f * i, -0.02f * i, i % 5 == 0 ? std::numeric_limits<float>::quiet_NaN() : 1.0f + 0.1f * i);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_bag_seeds DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  const Eigen::Isometry3d base = Eigen::Translation3d(1.0, 2.0, 0.0) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d mount(Eigen::Translation3d(0.1, 0.0, 1.0));
  {
    cbostm::test::BagWriter bag((dir / "cloud_tf.bag").string());
    bag.transform("base_link", "camera", mount, stamp(100, 0), true);
    bag.transform("map", "base_link", base, stamp(100, 0), false);
    bag.transform("map", "base_link", base, stamp(101, 500), false);
    bag.cloud("/camera/depth/points", cbostm::test::cloud_message(small_cloud(4, 3), stamp(100, 0, "camera"),
                                                                  {true, false, false, false}));
    bag.cloud("/camera/depth/points", cbostm::test::cloud_message(small_cloud(6, 1), stamp(101, 500, "camera"),
                                                                  {false, true, false, false}));
  }
  {
    cbostm::test::BagWriter bag((dir / "cloud_double_big_endian.bag").string());
    bag.transform("map", "camera", mount, stamp(100, 0), true);
    bag.cloud("/points", cbostm::test::cloud_message(small_cloud(3, 2), stamp(100, 0, "camera"), {true, false, true, true}));
  }
  {
    cbostm::test::BagWriter bag((dir / "depth_image.bag").string());
    bag.transform("map", "camera", mount, stamp(100, 0), true);
    cbostm::bag::ImageMessage image;
    image.header = stamp(100, 0, "camera");
    image.width = 4;
    image.height = 3;
    image.encoding = "16UC1";
    image.step = 8;
    for (std::uint16_t i = 0; i < 12; ++i) {
      const std::uint16_t mm = i % 4 == 0 ? 0 : 1000 + i;
      image.data.push_back(static_cast<std::uint8_t>(mm & 0xff));
      image.data.push_back(static_cast<std::uint8_t>(mm >> 8));
    }
    cbostm::bag::CameraInfoMessage info;
    info.header = image.header;
    info.width = 4;
    info.height = 3;
    const double K[9] = {5.0, 0, 2.0, 0, 5.0, 1.5, 0, 0, 1};
    std::memcpy(info.K, K, sizeof K);
    bag.camera_info("/camera/depth/camera_info", info);
    bag.image("/camera/depth/image_raw", image);

    // The same image as compressed_depth_image_transport sends it: a 12-byte header, then a PNG.
    const std::filesystem::path png = dir / "make_bag_seeds.tmp.png";
    cbostm::write_depth_png(png, {image.data.data(), 4, 3, 8, cbostm::DepthPixel::u16, false});
    std::ifstream in(png, std::ios::binary);
    cbostm::bag::CompressedImageMessage compressed{image.header, "32FC1; compressedDepth png",
                                                   std::vector<std::uint8_t>(12, 0)};
    const float quantisation[2] = {2000.0f, -50.0f};
    std::memcpy(compressed.data.data() + 4, quantisation, sizeof quantisation);
    compressed.data.insert(compressed.data.end(), std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    std::filesystem::remove(png);
    bag.compressed_image("/camera/depth/image_raw/compressedDepth", compressed);
  }
  return 0;
}
