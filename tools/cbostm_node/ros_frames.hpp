#pragma once
// ROS messages as the library's frames: a PointCloud2 read in place where it can be, a depth
// Image with its CameraInfo turned into an organised frame, a TF transform as W_T_S. Each throws
// cbostm::Error saying what in the message is wrong.
#include <cbostm/core/frame.hpp>
#include <cbostm/core/frame_view.hpp>

#include <geometry_msgs/Transform.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Geometry>

#include <string>

namespace cbostm_node {

// A view of the cloud's own bytes when x, y and z are float32 in this machine's byte order (what
// every depth driver publishes); otherwise the points are converted into `scratch` and the view is
// of it. `msg` (or `scratch`) must outlive the view.
[[nodiscard]] cbostm::FrameView view_of_cloud(const sensor_msgs::PointCloud2& msg, cbostm::Frame& scratch,
                                              const std::string& source);

// A 16UC1 / mono16 (millimetres) or 32FC1 (metres) depth image as an organised frame, with the
// pinhole intrinsics of `info` (which must be of the same size).
[[nodiscard]] cbostm::Frame frame_of_depth_image(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                                                 const std::string& source);

[[nodiscard]] Eigen::Isometry3d isometry_of(const geometry_msgs::Transform& t);

}  // namespace cbostm_node
