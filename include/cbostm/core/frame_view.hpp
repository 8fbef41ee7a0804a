#pragma once
// A depth frame in memory someone else owns: a driver's buffer, the data of a
// sensor_msgs/PointCloud2, the points of a pcl::PointCloud<pcl::PointXYZ>, or a cbostm::Frame.
// Nothing is copied; the memory must outlive the view. Every stage of the pipeline reads frames
// through it (docs/building.md, "Frames from memory").
#include <cbostm/core/frame.hpp>

#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>
#include <vector>

namespace cbostm {

// Where x, y and z sit in one point, in bytes: each a native-endian float32.
struct PointLayout {
  std::size_t point_step = 3 * sizeof(float);  // bytes from one point to the next within a row
  std::size_t x_offset = 0;
  std::size_t y_offset = sizeof(float);
  std::size_t z_offset = 2 * sizeof(float);
};

class FrameView {
 public:
  FrameView() = default;
  // `width` x `height` points, row-major, the first at `data`. Rows are `row_step` bytes apart
  // (0: width * point_step, no padding between rows). Throws cbostm::Error when a field does not
  // fit in a point or a row is shorter than its points.
  FrameView(const void* data, std::uint32_t width, std::uint32_t height, PointLayout layout, std::size_t row_step = 0);
  // A file's frame, with its sensor pose and source. Implicit: a Frame is read as a view of itself.
  FrameView(const Frame& frame);  // NOLINT(google-explicit-constructor)
  // Points already in memory as Eigen vectors (a crop, a test's points): unorganised.
  FrameView(const std::vector<Eigen::Vector3f>& points);  // NOLINT(google-explicit-constructor)

  [[nodiscard]] std::uint32_t width() const { return width_; }
  [[nodiscard]] std::uint32_t height() const { return height_; }
  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(width_) * height_; }
  [[nodiscard]] bool empty() const { return size() == 0; }
  [[nodiscard]] bool organised() const { return height_ > 1; }
  [[nodiscard]] const PointLayout& layout() const { return layout_; }
  [[nodiscard]] std::size_t row_step() const { return row_step_; }
  // x, y, z packed as three floats (a Frame's own memory): the fast loops read them in eights.
  [[nodiscard]] bool packed() const;
  // Rows follow one another without padding, so the points can be walked as one run.
  [[nodiscard]] bool contiguous() const { return row_step_ == width_ * layout_.point_step; }
  [[nodiscard]] const std::byte* row(std::uint32_t r) const { return data_ + r * row_step_; }

  // Point i (row-major), as stored: NaN where the sensor had no return.
  [[nodiscard]] Eigen::Vector3f point(std::size_t i) const {
    const std::byte* p = contiguous() ? data_ + i * layout_.point_step
                                      : row(static_cast<std::uint32_t>(i / width_)) + (i % width_) * layout_.point_step;
    return at(p);
  }
  // The point whose bytes start at `p` (inside this view).
  [[nodiscard]] Eigen::Vector3f at(const std::byte* p) const {
    float x, y, z;
    std::memcpy(&x, p + layout_.x_offset, sizeof x);
    std::memcpy(&y, p + layout_.y_offset, sizeof y);
    std::memcpy(&z, p + layout_.z_offset, sizeof z);
    return {x, y, z};
  }

  // Pose of the sensor in the world (p_W = W_T_S * p_S) where the source knows it; nullopt else.
  std::optional<Eigen::Isometry3d> W_T_S;
  // Where the frame came from, for messages (a file name, a topic and stamp); may be empty.
  std::string_view source;
  // Time of capture, seconds since the Unix epoch, where the source knows it.
  std::optional<double> stamp;
  // The pinhole camera whose pixels the points of an organised view are, where the source knows it
  // (a depth image's camera_info); see frame_camera().
  std::optional<PinholeIntrinsics> intrinsics;

 private:
  const std::byte* data_ = nullptr;
  std::uint32_t width_ = 0;
  std::uint32_t height_ = 1;
  PointLayout layout_;
  std::size_t row_step_ = 0;
};

// The points of `view` copied into a Frame (to write it to a file, or keep it past the buffer).
[[nodiscard]] Frame to_frame(const FrameView& view);

}  // namespace cbostm
