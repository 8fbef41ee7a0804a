// Built as C++17 (src/bag/CMakeLists.txt): ROS 1's generated message headers use
// std::allocator<void>::rebind, which C++20 removed.
#include "bag/serialized_messages.hpp"

#include "bag/serialized_lengths.hpp"

#include <cbostm/core/error.hpp>

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>

namespace cbostm::bag {
namespace {

// The message of type T in the bytes, once their lengths are known to fit them (ROS resizes a
// vector to a claimed length before it checks the bytes are there).
template <typename T>
bool deserialize(const std::uint8_t* data, std::size_t size, SerializedType type, T& msg) {
  if (!serialized_lengths_fit(data, size, type)) return false;
  try {
    // IStream only reads; it takes a non-const pointer.
    ros::serialization::IStream in(const_cast<std::uint8_t*>(data), static_cast<std::uint32_t>(size));
    ros::serialization::deserialize(in, msg);
  } catch (const ros::Exception& e) {
    throw Error(e.what());
  }
  return true;
}

MessageHeader header_of(const std_msgs::Header& h, const MessageHeader& record) {
  MessageHeader out;
  out.frame_id = h.frame_id;
  const bool zero = h.stamp.isZero();
  out.sec = zero ? record.sec : h.stamp.sec;
  out.nsec = zero ? record.nsec : h.stamp.nsec;
  return out;
}

}  // namespace

bool cloud_from_serialized(const std::uint8_t* data, std::size_t size, const MessageHeader& record, CloudMessage& out) {
  sensor_msgs::PointCloud2 m;
  if (!deserialize(data, size, SerializedType::point_cloud2, m)) return false;
  out.header = header_of(m.header, record);
  out.width = m.width;
  out.height = m.height;
  out.big_endian = m.is_bigendian != 0;
  out.point_step = m.point_step;
  out.row_step = m.row_step;
  for (const auto& f : m.fields) out.fields.push_back({f.name, f.offset, f.datatype, f.count});
  out.data = std::move(m.data);
  return true;
}

bool image_from_serialized(const std::uint8_t* data, std::size_t size, const MessageHeader& record, ImageMessage& out) {
  sensor_msgs::Image m;
  if (!deserialize(data, size, SerializedType::image, m)) return false;
  out.header = header_of(m.header, record);
  out.width = m.width;
  out.height = m.height;
  out.encoding = m.encoding;
  out.big_endian = m.is_bigendian != 0;
  out.step = m.step;
  out.data = std::move(m.data);
  return true;
}

bool compressed_from_serialized(const std::uint8_t* data, std::size_t size, const MessageHeader& record,
                                CompressedImageMessage& out) {
  sensor_msgs::CompressedImage m;
  if (!deserialize(data, size, SerializedType::compressed_image, m)) return false;
  out.header = header_of(m.header, record);
  out.format = m.format;
  out.data = std::move(m.data);
  return true;
}

bool camera_info_from_serialized(const std::uint8_t* data, std::size_t size, const MessageHeader& record,
                                 CameraInfoMessage& out) {
  sensor_msgs::CameraInfo m;
  if (!deserialize(data, size, SerializedType::camera_info, m)) return false;
  out.header = header_of(m.header, record);
  out.width = m.width;
  out.height = m.height;
  std::copy(m.K.begin(), m.K.end(), out.K);
  return true;
}

bool tf_from_serialized(const std::uint8_t* data, std::size_t size, std::vector<TransformMessage>& out) {
  tf2_msgs::TFMessage m;
  if (!deserialize(data, size, SerializedType::tf_message, m)) return false;
  for (const auto& t : m.transforms) {
    TransformMessage o;
    o.header.frame_id = t.header.frame_id;
    o.header.sec = t.header.stamp.sec;
    o.header.nsec = t.header.stamp.nsec;
    o.child_frame_id = t.child_frame_id;
    const auto& p = t.transform.translation;
    const auto& q = t.transform.rotation;
    o.translation[0] = p.x, o.translation[1] = p.y, o.translation[2] = p.z;
    o.rotation[0] = q.x, o.rotation[1] = q.y, o.rotation[2] = q.z, o.rotation[3] = q.w;
    out.push_back(std::move(o));
  }
  return true;
}

}  // namespace cbostm::bag
