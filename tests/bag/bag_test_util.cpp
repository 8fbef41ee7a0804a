#include "bag_test_util.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

namespace cbostm::test {
namespace {

template <typename T>
void put(std::vector<std::uint8_t>& data, std::size_t at, T value, bool big_endian) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(bytes, bytes + sizeof(T));
  std::memcpy(data.data() + at, bytes, sizeof(T));
}

}  // namespace

bag::MessageHeader stamp(std::uint32_t sec, std::uint32_t nsec, const std::string& frame_id) {
  bag::MessageHeader h;
  h.sec = sec;
  h.nsec = nsec;
  h.frame_id = frame_id;
  return h;
}

bag::CloudMessage cloud_message(const Frame& frame, const bag::MessageHeader& header, const CloudLayout& layout) {
  bag::CloudMessage c;
  c.header = header;
  c.width = frame.width;
  c.height = frame.height;
  c.big_endian = layout.big_endian;
  const std::uint8_t type = layout.float64 ? bag::float64 : bag::float32;
  const std::uint32_t size = layout.float64 ? 8 : 4;
  std::uint32_t ox = 0, oy = size, oz = 2 * size;
  if (layout.shuffled) {
    c.fields.push_back({"intensity", 0, bag::float32, 1});
    oz = 4;
    ox = 4 + size;
    oy = 4 + 2 * size;
    c.fields.push_back({"z", oz, type, 1});
    c.fields.push_back({"x", ox, type, 1});
    c.fields.push_back({"y", oy, type, 1});
    c.point_step = 4 + 3 * size;
  } else {
    c.fields.push_back({"x", ox, type, 1});
    c.fields.push_back({"y", oy, type, 1});
    c.fields.push_back({"z", oz, type, 1});
    c.point_step = 3 * size;
  }
  if (layout.padded_rgb) {
    c.fields.push_back({"rgb", 4 * size, bag::float32, 1});
    c.point_step = 8 * size;
  }
  c.row_step = c.width * c.point_step;
  c.data.assign(std::size_t{c.row_step} * c.height, 0);
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const std::size_t at = i * c.point_step;
    const Eigen::Vector3f& p = frame.points[i];
    if (layout.float64) {
      put<double>(c.data, at + ox, p.x(), layout.big_endian);
      put<double>(c.data, at + oy, p.y(), layout.big_endian);
      put<double>(c.data, at + oz, p.z(), layout.big_endian);
    } else {
      put<float>(c.data, at + ox, p.x(), layout.big_endian);
      put<float>(c.data, at + oy, p.y(), layout.big_endian);
      put<float>(c.data, at + oz, p.z(), layout.big_endian);
    }
    if (layout.shuffled) put<float>(c.data, at, 7.0f, layout.big_endian);
    if (layout.padded_rgb) put<float>(c.data, at + 4 * size, std::bit_cast<float>(0x00ff8040u), layout.big_endian);
  }
  return c;
}

bag::ImageMessage small_image(const bag::MessageHeader& header, const std::string& encoding) {
  bag::ImageMessage image;
  image.header = header;
  image.width = 4;
  image.height = 3;
  image.encoding = encoding;
  image.step = encoding == "rgb8" ? 12 : 8;
  image.data.assign(std::size_t{image.step} * image.height, 1);
  return image;
}

bag::CameraInfoMessage vga_camera_info(const bag::MessageHeader& header) {
  bag::CameraInfoMessage info;
  info.header = header;
  info.width = 640;
  info.height = 480;
  const double K[9] = {570, 0, 320, 0, 570, 240, 0, 0, 1};
  std::copy(K, K + 9, info.K);
  return info;
}

}  // namespace cbostm::test
