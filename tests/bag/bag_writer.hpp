#pragma once
// Writes ROS 1 bags for the tests and the fuzz seeds, with rosbag_storage's own writer: clouds,
// depth images, camera infos and TF given as the plain structs of include/cbostm/bag/ros_messages.hpp. Std and
// Eigen only here; its .cpp is C++17 (ROS 1's message headers are not C++20).
#include <cbostm/bag/ros_messages.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>

namespace cbostm::test {

class BagWriter {
 public:
  explicit BagWriter(const std::string& path);  // created, or truncated
  ~BagWriter();                                  // closes the bag (writes its index)
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // Each message is recorded at its header's stamp (at 1 s when that is zero).
  void cloud(const std::string& topic, const bag::CloudMessage& cloud);
  void image(const std::string& topic, const bag::ImageMessage& image);
  void compressed_image(const std::string& topic, const bag::CompressedImageMessage& image);
  void camera_info(const std::string& topic, const bag::CameraInfoMessage& info);
  // parent_T_child on /tf, or on /tf_static when `is_static`.
  void transform(const std::string& parent, const std::string& child, const Eigen::Isometry3d& parent_T_child,
                 const bag::MessageHeader& stamp, bool is_static);
  // A std_msgs/String, for a topic of a type no frame is made of.
  void text(const std::string& topic, const std::string& text, const bag::MessageHeader& stamp);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cbostm::test
