#pragma once
// Rosbags as inputs of classify and patrol: --topic, --camera-info-topic, and the world frame from
// the site file.
#include <cbostm/bag/bag_frames.hpp>
#include <cbostm/match/site.hpp>

#include <CLI/CLI.hpp>

#include <string>

namespace cboscan {

struct BagInputOptions {
  std::string topic;
  std::string camera_info_topic;
  double tf_tolerance = 0.0;

  void add_to(CLI::App& cmd);
  // How to read `bag`: the --topic, else its one PointCloud2 or Image topic (an error naming the
  // bag and its topics when it has none or several); W = the site's world_frame.
  [[nodiscard]] cbostm::BagReadOptions read_options(const cbostm::BagReader& bag, const cbostm::Site& site) const;
};

// "NAME: sensor pose from TF 5.604 s after its stamp (--tf-tolerance)" when the message's pose is
// not from its own stamp; empty when it is.
[[nodiscard]] std::string tf_offset_note(const cbostm::BagMessage& message);

}  // namespace cboscan
