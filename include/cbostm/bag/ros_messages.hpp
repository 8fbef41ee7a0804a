#pragma once
// The ROS messages cbostm reads, as plain structs: the code that sees ROS types (the bag reader's
// ros_bag_file.cpp, cbostm_node's ROS side, compiled as C++17 because ROS 1's message headers are
// not C++20) copies or points them into these, and the decoders (message_frames.hpp) work on these
// alone. Std only, C++17 and C++20.
#include <cstdint>
#include <string>
#include <vector>

namespace cbostm::bag {

// sensor_msgs/PointField datatypes.
enum PointFieldType : std::uint8_t { int8 = 1, uint8 = 2, int16 = 3, uint16 = 4, int32 = 5, uint32 = 6, float32 = 7, float64 = 8 };

struct PointField {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
  std::uint32_t count = 0;
};

struct MessageHeader {
  std::string frame_id;
  // The header's stamp, else the bag's record time; sec + nsec kept for names ("…@1527240251.981310000").
  std::uint32_t sec = 0, nsec = 0;
  [[nodiscard]] double stamp() const { return sec + nsec * 1e-9; }
};

struct CloudMessage {
  MessageHeader header;
  std::uint32_t width = 0, height = 0;
  std::vector<PointField> fields;
  bool big_endian = false;
  std::uint32_t point_step = 0, row_step = 0;
  std::vector<std::uint8_t> data;
};

struct ImageMessage {
  MessageHeader header;
  std::uint32_t width = 0, height = 0;
  std::string encoding;
  bool big_endian = false;
  std::uint32_t step = 0;
  std::vector<std::uint8_t> data;
};

// sensor_msgs/CompressedImage; compressedDepth: format "16UC1; compressedDepth png" (or 32FC1),
// data = a 12-byte header (int32 format, float32 depth quantisation A, B) then a 16-bit PNG.
struct CompressedImageMessage {
  MessageHeader header;
  std::string format;
  std::vector<std::uint8_t> data;
};

struct CameraInfoMessage {
  MessageHeader header;
  std::uint32_t width = 0, height = 0;
  double K[9] = {};  // row-major 3x3: fx 0 cx, 0 fy cy, 0 0 1
};

}  // namespace cbostm::bag
