#pragma once
// Messages for test bags made from frames: a PointCloud2 in one of several layouts, a depth Image
// and its CameraInfo.
#include <cbostm/bag/ros_messages.hpp>

#include <cbostm/core/frame.hpp>

#include <string>

namespace cbostm::test {

struct CloudLayout {
  bool padded_rgb = false;  // x y z at 0/4/8, rgb at 16, point_step 32 (the jsk bag's layout)
  bool shuffled = false;    // intensity, z, x, y: the coordinates neither first nor in order
  bool big_endian = false;
  bool float64 = false;
};

[[nodiscard]] bag::MessageHeader stamp(std::uint32_t sec, std::uint32_t nsec, const std::string& frame_id = "");

// The frame's points (organised when it is) as a PointCloud2.
[[nodiscard]] bag::CloudMessage cloud_message(const Frame& frame, const bag::MessageHeader& header,
                                              const CloudLayout& layout = {});

// A 4 x 3 image of `encoding` (rgb8: 3 bytes a pixel, else 2), every byte 1.
[[nodiscard]] bag::ImageMessage small_image(const bag::MessageHeader& header, const std::string& encoding);

// The CameraInfo of a 640 x 480 Kinect-like camera (fx = fy = 570).
[[nodiscard]] bag::CameraInfoMessage vga_camera_info(const bag::MessageHeader& header);

}  // namespace cbostm::test
