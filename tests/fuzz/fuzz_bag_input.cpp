#include "fuzz_input.hpp"

#include <cbostm/bag/bag_frames.hpp>
#include <cbostm/core/error.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace cbostm::fuzz {
namespace {

// One file per process, rewritten for every input, in /dev/shm when there is one (rosbag_storage
// reads files only).
struct ScratchBag {
  std::filesystem::path path;
  ScratchBag() {
    const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm") ? std::filesystem::path("/dev/shm")
                                                                                 : std::filesystem::temp_directory_path();
    path = dir / ("cbostm_fuzz_" + std::to_string(::getpid()) + ".bag");
  }
  ~ScratchBag() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

}  // namespace

void read_bag_input(std::string_view bytes) {
  static const ScratchBag scratch;
  {
    std::ofstream out(scratch.path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", scratch.path.c_str());
      std::abort();
    }
  }
  try {
    const BagReader reader(scratch.path);
    for (const BagTopic& topic : reader.topics()) {
      if (topic.type.find("sensor_msgs/PointCloud2") == std::string::npos &&
          topic.type.find("sensor_msgs/Image") == std::string::npos &&
          topic.type.find("sensor_msgs/CompressedImage") == std::string::npos)
        continue;
      BagReadOptions options;
      options.topic = topic.name;
      options.limits = fuzz_limits();
      try {
        reader.read(options, [](BagMessage&& m) {
          if (m.frame) check_frame(*m.frame);
          return true;
        });
      } catch (const Error&) {
        // This topic refused (e.g. an Image topic without CameraInfo); the next may read.
      }
    }
  } catch (const Error&) {
    // A clean refusal is a correct answer.
  }
}

}  // namespace cbostm::fuzz
