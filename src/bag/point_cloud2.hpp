#pragma once
// sensor_msgs/PointCloud2 to a frame: x, y, z (float32 or float64, count 1) found by name at any
// offset within point_step, among any other fields (rgb, intensity, padding); either byte order;
// organised (height > 1) or not. NaN and Inf points are kept as NaN so an organised frame keeps
// its shape. Throws cbostm::Error "<name>: <what is wrong>" for a cloud whose layout does not add up.
#include "bag/bag_messages.hpp"

#include <cbostm/core/frame.hpp>
#include <cbostm/io/frame_io.hpp>

#include <string>

namespace cbostm::bag {

[[nodiscard]] Frame cloud_to_frame(const CloudMessage& cloud, const std::string& name, const ReadLimits& limits);

}  // namespace cbostm::bag
