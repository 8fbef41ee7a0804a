#include "bag_input.hpp"

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <cmath>

namespace cboscan {

void BagInputOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--topic", topic,
                 "Rosbag inputs: the PointCloud2, depth Image or compressedDepth CompressedImage topic (default: the bag's only one)");
  cmd.add_option("--camera-info-topic", camera_info_topic,
                 "Rosbag inputs: the CameraInfo of a depth Image topic (default: camera_info beside it)");
  cmd.add_option("--tf-tolerance", tf_tolerance,
                 "Rosbag inputs: without TF at a message's stamp, use it at the nearest /tf stamp within this many "
                 "seconds (default 0: only at the stamp)")
      ->check(CLI::Range(0.0, 1e6));
}

cbostm::BagReadOptions BagInputOptions::read_options(const cbostm::BagReader& bag, const cbostm::Site& site) const {
  cbostm::BagReadOptions options;
  options.world_frame = site.world_frame;
  options.camera_info_topic = camera_info_topic;
  options.tf_tolerance = tf_tolerance;
  options.limits = cbostm::ReadLimits::from_environment();
  options.topic = topic;
  if (!options.topic.empty()) return options;
  std::vector<std::string> frame_topics;
  std::string all;
  for (const auto& t : bag.topics()) {
    all += fmt::format("{}{} ({})", all.empty() ? "" : ", ", t.name, t.type);
    if (t.type.find("sensor_msgs/PointCloud2") != std::string::npos || t.type.find("sensor_msgs/Image") != std::string::npos ||
        t.type.find("sensor_msgs/CompressedImage") != std::string::npos)
      frame_topics.push_back(t.name);
  }
  if (frame_topics.size() != 1)
    throw cbostm::Error(fmt::format("{}: {} PointCloud2, Image or CompressedImage topics; choose one with --topic (topics: {})",
                                    bag.path().string(), frame_topics.empty() ? "no" : "several",
                                    all.empty() ? "none" : all));
  options.topic = frame_topics.front();
  return options;
}

std::string tf_offset_note(const cbostm::BagMessage& m) {
  if (m.tf_offset == 0.0) return {};
  return fmt::format("{}: sensor pose from TF {:.3f} s {} its stamp (--tf-tolerance)", m.name, std::abs(m.tf_offset),
                     m.tf_offset > 0 ? "after" : "before");
}

}  // namespace cboscan
