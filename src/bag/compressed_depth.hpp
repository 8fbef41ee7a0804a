#pragma once
// sensor_msgs/CompressedImage of compressed_depth_image_transport ("compressedDepth") to the depth
// Image it was made from: 16UC1 as the PNG holds it (millimetres); 32FC1 from the PNG's quantised
// inverse depth, depth = A / (v - B) with A, B from the 12-byte header, v = 0 no return. Throws
// cbostm::Error "<name>: <what is wrong>" for another format (JPEG, RVL), a short header or a bad PNG.
#include "bag/bag_messages.hpp"

#include <cbostm/io/frame_io.hpp>

#include <string>

namespace cbostm::bag {

[[nodiscard]] ImageMessage decode_compressed_depth(const CompressedImageMessage& message, const std::string& name,
                                                   const ReadLimits& limits);

}  // namespace cbostm::bag
