#pragma once
// A message's serialized bytes (as a bag holds them) to the plain structs of ros_messages.hpp:
// serialized_lengths_fit first, then ROS 1's own deserializer over the bytes. The bag reader decodes
// every message with these, and fuzz_bag_messages feeds them arbitrary bytes, so both run the same
// code. Std only, C++17 and C++20; the .cpp is built as C++17 (ROS 1's message headers).
#include <cbostm/bag/ros_messages.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cbostm::bag {

// A geometry_msgs/TransformStamped of a tf2_msgs/TFMessage; the header's stamp as recorded (zero kept).
struct TransformMessage {
  MessageHeader header;  // frame_id: the parent frame
  std::string child_frame_id;
  double translation[3] = {};
  double rotation[4] = {};  // x, y, z, w
};

// Each returns false, `out` untouched, when a string or array claims more bytes than `size`. A zero
// header stamp becomes `record`'s (the bag's record time). Throws cbostm::Error with ROS's own words
// (the caller names the message) when the bytes end before the message does.
bool cloud_from_serialized(const std::uint8_t* data, std::size_t size, const MessageHeader& record, CloudMessage& out);
bool image_from_serialized(const std::uint8_t* data, std::size_t size, const MessageHeader& record, ImageMessage& out);
bool compressed_from_serialized(const std::uint8_t* data, std::size_t size, const MessageHeader& record,
                                CompressedImageMessage& out);
bool camera_info_from_serialized(const std::uint8_t* data, std::size_t size, const MessageHeader& record,
                                 CameraInfoMessage& out);
bool tf_from_serialized(const std::uint8_t* data, std::size_t size, std::vector<TransformMessage>& out);

}  // namespace cbostm::bag
