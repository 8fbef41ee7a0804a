#pragma once
// The one class that touches rosbag_storage and tf2: opens a bag, lists its topics, hands out the
// messages of a topic as plain structs (cbostm/bag/ros_messages.hpp), and answers TF lookups from the bag's
// /tf and /tf_static. Every ROS or Boost exception becomes a cbostm::Error naming the bag. Std and
// Eigen only, C++17: its .cpp is built as C++17 (ROS 1's message headers are not C++20).
#include <cbostm/bag/ros_messages.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cbostm::bag {

struct TopicSummary {
  std::string name;
  std::vector<std::string> types;  // one per distinct type recorded on it, sorted
  std::uint64_t messages = 0;
};

struct RawMessage {
  enum class Kind { cloud, image, compressed, other };
  Kind kind = Kind::other;
  std::string type;           // as the bag's connection names it
  double record_time = 0.0;   // when the bag recorded it
  std::uint64_t bytes = 0;    // serialized size
  bool too_big = false;       // bytes beyond the caller's limit: not decoded
  bool lengths_fit = true;    // false: a string or array claims more bytes than the message has; not decoded
  CloudMessage cloud;         // kind == cloud
  ImageMessage image;         // kind == image
  CompressedImageMessage compressed;  // kind == compressed
};

class RosBagFile {
 public:
  // Throws cbostm::Error "<path>: not a readable ROS bag: <why>".
  explicit RosBagFile(const std::string& path);
  ~RosBagFile();
  RosBagFile(const RosBagFile&) = delete;
  RosBagFile& operator=(const RosBagFile&) = delete;

  [[nodiscard]] const std::string& path() const;
  [[nodiscard]] std::vector<TopicSummary> topics() const;

  // The messages of `topic` in time order, each decoded if its type is one of ros_messages.hpp's and
  // its serialized size is at most `max_bytes`. Stops when `visit` returns false. Throws
  // cbostm::Error naming the bag when a record cannot be read.
  void for_each(const std::string& topic, std::uint64_t max_bytes,
                const std::function<bool(RawMessage&&)>& visit) const;

  // Every sensor_msgs/CameraInfo of `topic`, in time order (empty when there is none).
  [[nodiscard]] std::vector<CameraInfoMessage> camera_infos(const std::string& topic) const;

  // target_T_source at the time of `at` from the bag's TF, or nullopt with `why` set (tf2's own
  // words). Exact to the nanosecond: a transform recorded once matches only its own stamp. With a
  // `tolerance` [s], when there is none at that time, the one at the nearest time a /tf message was
  // stamped within it; `offset` is that time minus the stamp (0 when exact).
  [[nodiscard]] std::optional<Eigen::Isometry3d> lookup(const std::string& target, const std::string& source,
                                                        const MessageHeader& at, double tolerance, double& offset,
                                                        std::string& why) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cbostm::bag
