#pragma once
// sensor_msgs/Image depth with its sensor_msgs/CameraInfo to an organised frame: 16UC1 (and
// mono16) in millimetres, 32FC1 in metres, through cbostm::depth_to_frame. Throws cbostm::Error
// "<name>: <what is wrong>" for another encoding, rows shorter than the pixels, or a CameraInfo
// whose size or focal lengths do not fit the image.
#include "bag/bag_messages.hpp"

#include <cbostm/core/frame.hpp>
#include <cbostm/io/frame_io.hpp>

#include <string>

namespace cbostm::bag {

[[nodiscard]] Frame image_to_frame(const ImageMessage& image, const CameraInfoMessage& info,
                                   const std::string& info_topic, const std::string& name, const ReadLimits& limits);

}  // namespace cbostm::bag
