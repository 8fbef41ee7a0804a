#include "ros_frames.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_image.hpp>

#include <sensor_msgs/PointField.h>
#include <sensor_msgs/image_encodings.h>

#include <fmt/core.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace cbostm_node {
namespace {

using sensor_msgs::PointField;

const PointField* field_named(const sensor_msgs::PointCloud2& msg, const char* name) {
  for (const PointField& f : msg.fields)
    if (f.name == name) return &f;
  return nullptr;
}

// The value of a float32 or float64 field, whatever the message's byte order.
float read_coordinate(const std::uint8_t* p, std::uint8_t datatype, bool swap) {
  if (datatype == PointField::FLOAT32) {
    std::uint32_t bits;
    std::memcpy(&bits, p, sizeof bits);
    if (swap) bits = __builtin_bswap32(bits);
    return std::bit_cast<float>(bits);
  }
  std::uint64_t bits;
  std::memcpy(&bits, p, sizeof bits);
  if (swap) bits = __builtin_bswap64(bits);
  const double d = std::bit_cast<double>(bits);
  // Beyond float's range is no point a depth camera sees; a plain cast would be undefined.
  return std::isfinite(d) && std::abs(d) < std::numeric_limits<float>::max() ? static_cast<float>(d)
                                                                             : std::numeric_limits<float>::quiet_NaN();
}

}  // namespace

cbostm::FrameView view_of_cloud(const sensor_msgs::PointCloud2& msg, cbostm::Frame& scratch, const std::string& source) {
  const PointField* xyz[3] = {field_named(msg, "x"), field_named(msg, "y"), field_named(msg, "z")};
  for (int i = 0; i < 3; ++i) {
    if (!xyz[i]) throw cbostm::Error(fmt::format("{}: PointCloud2 without a field '{}'", source, "xyz"[i]));
    if (xyz[i]->datatype != PointField::FLOAT32 && xyz[i]->datatype != PointField::FLOAT64)
      throw cbostm::Error(fmt::format("{}: PointCloud2 field '{}' is of datatype {}, not float32 or float64", source,
                                      "xyz"[i], int(xyz[i]->datatype)));
    const std::size_t bytes = xyz[i]->datatype == PointField::FLOAT32 ? 4 : 8;
    if (xyz[i]->offset + bytes > msg.point_step)
      throw cbostm::Error(fmt::format("{}: PointCloud2 field '{}' at offset {} does not fit a point of {} bytes",
                                      source, "xyz"[i], xyz[i]->offset, msg.point_step));
  }
  if (msg.width == 0 || msg.height == 0) throw cbostm::Error(fmt::format("{}: empty PointCloud2", source));
  if (static_cast<std::uint64_t>(msg.width) * msg.point_step > msg.row_step)
    throw cbostm::Error(fmt::format("{}: PointCloud2 row_step {} is shorter than width {} x point_step {}", source,
                                    msg.row_step, msg.width, msg.point_step));
  if (static_cast<std::uint64_t>(msg.row_step) * msg.height > msg.data.size())
    throw cbostm::Error(fmt::format("{}: PointCloud2 data holds {} bytes, its header says {} rows of {}", source,
                                    msg.data.size(), msg.height, msg.row_step));
  const bool swap = msg.is_bigendian != (std::endian::native == std::endian::big);
  const bool in_place = !swap && xyz[0]->datatype == PointField::FLOAT32 && xyz[1]->datatype == PointField::FLOAT32 &&
                        xyz[2]->datatype == PointField::FLOAT32;
  if (in_place) {
    cbostm::PointLayout layout{msg.point_step, xyz[0]->offset, xyz[1]->offset, xyz[2]->offset};
    return cbostm::FrameView(msg.data.data(), msg.width, msg.height, layout, msg.row_step);
  }
  scratch = cbostm::Frame{};
  scratch.width = msg.width;
  scratch.height = msg.height;
  scratch.source = source;
  scratch.points.resize(static_cast<std::size_t>(msg.width) * msg.height);
  std::size_t i = 0;
  for (std::uint32_t r = 0; r < msg.height; ++r) {
    const std::uint8_t* row = msg.data.data() + static_cast<std::size_t>(r) * msg.row_step;
    for (std::uint32_t c = 0; c < msg.width; ++c, ++i) {
      const std::uint8_t* p = row + static_cast<std::size_t>(c) * msg.point_step;
      for (int k = 0; k < 3; ++k) scratch.points[i][k] = read_coordinate(p + xyz[k]->offset, xyz[k]->datatype, swap);
    }
  }
  return cbostm::FrameView(scratch);
}

cbostm::Frame frame_of_depth_image(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                                   const std::string& source) {
  namespace enc = sensor_msgs::image_encodings;
  cbostm::DepthImageView view;
  double scale = 1.0;
  if (image.encoding == enc::TYPE_16UC1 || image.encoding == enc::MONO16) {
    view.pixel = cbostm::DepthPixel::u16;
    scale = 0.001;  // REP 118: 16-bit depth is in millimetres
  } else if (image.encoding == enc::TYPE_32FC1) {
    view.pixel = cbostm::DepthPixel::f32;
  } else {
    throw cbostm::Error(fmt::format("{}: depth Image of encoding '{}'; expected 16UC1, mono16 or 32FC1", source,
                                    image.encoding));
  }
  const std::size_t pixel_bytes = view.pixel == cbostm::DepthPixel::u16 ? 2 : 4;
  if (static_cast<std::uint64_t>(image.width) * pixel_bytes > image.step ||
      static_cast<std::uint64_t>(image.step) * image.height > image.data.size())
    throw cbostm::Error(fmt::format("{}: depth Image of {}x{} with step {} holds {} bytes", source, image.width,
                                    image.height, image.step, image.data.size()));
  view.data = image.data.data();
  view.width = image.width;
  view.height = image.height;
  view.row_step = image.step;
  view.big_endian = image.is_bigendian != 0;
  cbostm::PinholeIntrinsics K;
  K.width = info.width;
  K.height = info.height;
  K.fx = info.K[0];
  K.cx = info.K[2];
  K.fy = info.K[4];
  K.cy = info.K[5];
  return cbostm::depth_to_frame(view, K, scale, source);
}

Eigen::Isometry3d isometry_of(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  return T;
}

}  // namespace cbostm_node
