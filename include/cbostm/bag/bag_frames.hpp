#pragma once
// Frames out of ROS 1 bags (format 2.0, read by Debian's rosbag_storage): each message of one topic
// as a cbostm::Frame, its sensor pose W_T_S looked up in the bag's own /tf and /tf_static at the
// message's stamp. Topic types: sensor_msgs/PointCloud2 (float32 or float64 x, y, z at any offset;
// organised or not; either byte order), sensor_msgs/Image depth (16UC1 in millimetres, 32FC1 in
// metres) and sensor_msgs/CompressedImage compressedDepth (PNG), the images with their
// sensor_msgs/CameraInfo. Nothing of ROS shows here (docs/file-formats.md).
#include <cbostm/core/frame.hpp>
#include <cbostm/io/frame_io.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cbostm {

struct BagTopic {
  std::string name;  // "/camera/depth/points"
  std::string type;  // "sensor_msgs/PointCloud2"; topics recorded with several types list them all, '|'-separated
  std::uint64_t messages = 0;
};

struct BagReadOptions {
  std::string topic;                // required
  std::string world_frame = "map";  // W: the TF frame the sensor's pose is wanted in (site file `world_frame`)
  // For an image topic; empty = <namespace>/camera_info beside it (/ns/image_raw, or
  // /ns/image_raw/compressedDepth -> /ns/camera_info).
  std::string camera_info_topic;
  // [s] When TF has no transform at a message's stamp (tf2 interpolates, never extrapolates), take
  // it at the nearest /tf stamp within this much; 0 = only at the stamp. For bags recorded with a
  // few seconds of TF missing around a message.
  double tf_tolerance = 0.0;
  ReadLimits limits;                // per message, as for a file
};

// One message of the topic: a frame, or why it cannot be one (a per-message refusal, e.g. no
// transform at its stamp, that a patrol records and skips).
struct BagMessage {
  std::string name;  // "FILE.bag:/topic@1527240251.981310000", also the frame's source
  double stamp = 0.0;  // the header's stamp (the bag's record time when the header has none)
  std::optional<Frame> frame;
  double tf_offset = 0.0;  // [s] the time of the TF used minus the stamp (non-zero only with a tf_tolerance)
  std::string refusal;  // when !frame: one line naming the bag, topic, stamp and what is wrong
};

class BagReader {
 public:
  // Opens the bag and reads its TF. Throws cbostm::Error naming the file for a missing, truncated
  // or malformed bag.
  explicit BagReader(const std::filesystem::path& bag);
  ~BagReader();
  BagReader(BagReader&&) noexcept;
  BagReader& operator=(BagReader&&) noexcept;

  [[nodiscard]] const std::filesystem::path& path() const;
  [[nodiscard]] std::vector<BagTopic> topics() const;  // sorted by name

  // Calls `on_message` for each message of options.topic in time order until it returns false.
  // Throws cbostm::Error (naming the bag) for a topic the bag lacks (listing those it has), one of a
  // type no frame can be made of, or a bag that turns out malformed while it is read; a message
  // that cannot be made a frame comes as a refusal instead.
  void read(const BagReadOptions& options, const std::function<bool(BagMessage&&)>& on_message) const;

  // Every message of the topic as a frame; throws cbostm::Error with the first refusal.
  [[nodiscard]] std::vector<Frame> read_frames(const BagReadOptions& options) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Was this cbostm built with rosbag support (CBOSTM_WITH_ROS)? Without it BagReader's constructor
// throws cbostm::Error saying so.
[[nodiscard]] bool bag_support_built();

// Is this path a rosbag by its name (.bag)?
[[nodiscard]] bool is_bag_file(const std::filesystem::path& path);

}  // namespace cbostm
