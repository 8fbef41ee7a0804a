#pragma once
// ROS messages (as the plain structs of ros_messages.hpp) to frames: what the bag reader and
// cbostm_node decode every message with, so that a bag and a live topic give the same frame.
#include <cbostm/bag/ros_messages.hpp>
#include <cbostm/core/frame.hpp>
#include <cbostm/io/frame_io.hpp>

#include <string>

namespace cbostm::bag {

// sensor_msgs/PointCloud2 to a frame: x, y, z (float32 or float64, count 1) found by name at any
// offset within point_step, among any other fields (rgb, intensity, padding); either byte order;
// organised (height > 1) or not. NaN and Inf points are kept as NaN so an organised frame keeps
// its shape. Throws cbostm::Error "<name>: <what is wrong>" for a cloud whose layout does not add up.
[[nodiscard]] Frame cloud_to_frame(const CloudMessage& cloud, const std::string& name, const ReadLimits& limits);

// sensor_msgs/Image depth with its sensor_msgs/CameraInfo to an organised frame: 16UC1 (and
// mono16) in millimetres, 32FC1 in metres, through cbostm::depth_to_frame. Throws cbostm::Error
// "<name>: <what is wrong>" for another encoding, rows shorter than the pixels, or a CameraInfo
// whose size or focal lengths do not fit the image.
[[nodiscard]] Frame image_to_frame(const ImageMessage& image, const CameraInfoMessage& info,
                                   const std::string& info_topic, const std::string& name, const ReadLimits& limits);

// sensor_msgs/CompressedImage of compressed_depth_image_transport ("compressedDepth") to the depth
// Image it was made from: 16UC1 as the PNG holds it (millimetres); 32FC1 from the PNG's quantised
// inverse depth, depth = A / (v - B) with A, B from the 12-byte header, v = 0 no return. Throws
// cbostm::Error "<name>: <what is wrong>" for another format (JPEG, RVL), a short header or a bad PNG.
[[nodiscard]] ImageMessage decode_compressed_depth(const CompressedImageMessage& message, const std::string& name,
                                                   const ReadLimits& limits);

}  // namespace cbostm::bag
