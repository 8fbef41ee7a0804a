#pragma once
// cbostm_node's ROS side: subscribes to the depth topics, looks the sensor up in TF, hands each
// frame to NodeCore (the library) and publishes the answer. C++17, as ROS 1's headers need; it sees
// cbostm only through node_core.hpp. Topics and parameters: docs/ros.md.
#include "node_core.hpp"

#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <string>

namespace cbostm_node {

// Reads ~site, ~templates, ... from the private node handle. Throws std::runtime_error without ~site.
[[nodiscard]] NodeConfig read_config(const ros::NodeHandle& pnh);

class InspectionNode {
 public:
  // Loads the site and templates and opens the map; throws when it cannot.
  InspectionNode(ros::NodeHandle nh, ros::NodeHandle pnh, NodeConfig config);

 private:
  void on_cloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void on_depth(const sensor_msgs::Image::ConstPtr& msg);
  void on_compressed_depth(const sensor_msgs::CompressedImage::ConstPtr& msg);
  void on_camera_info(const sensor_msgs::CameraInfo::ConstPtr& msg);
  void on_reload_timer(const ros::WallTimerEvent&);

  // A depth image, plain or compressed (`fill` copies the message into the library's struct): its
  // camera and pose, then the library; never throws.
  template <class Message, class Fill>
  void handle_depth(const std_msgs::Header& header, const std::string& topic, Fill fill);
  [[nodiscard]] static cbostm::bag::MessageHeader header_of(const std_msgs::Header& h);
  // The sensor's pose at the message's stamp, or why there is none.
  bool sensor_pose(const std_msgs::Header& header, Eigen::Isometry3d& W_T_S, std::string& why);
  // For a depth image: a CameraInfo seen, and the sensor's pose; else why not, naming the frame.
  bool camera_and_pose(const std_msgs::Header& header, const FrameStamp& at, Eigen::Isometry3d& W_T_S, std::string& why);
  void publish(const FrameReport& report);

  NodeCore core_;
  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  sensor_msgs::CameraInfo::ConstPtr camera_info_;
  ros::Subscriber cloud_sub_, depth_sub_, compressed_sub_, info_sub_;
  ros::Publisher states_pub_, alerts_pub_, diagnostics_pub_, markers_pub_;
  ros::WallTimer reload_timer_;
};

}  // namespace cbostm_node
