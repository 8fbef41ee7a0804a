#include <cbostm/core/frame_view.hpp>

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

namespace cbostm {

FrameView::FrameView(const void* data, std::uint32_t width, std::uint32_t height, PointLayout layout,
                     std::size_t row_step)
    : data_(static_cast<const std::byte*>(data)), width_(width), height_(height), layout_(layout) {
  row_step_ = row_step ? row_step : static_cast<std::size_t>(width) * layout.point_step;
  const std::size_t last = std::max({layout.x_offset, layout.y_offset, layout.z_offset}) + sizeof(float);
  if (last > layout.point_step)
    throw Error(fmt::format("frame view: a float at offset {} does not fit in a point of {} bytes", last - sizeof(float),
                            layout.point_step));
  if (row_step_ < static_cast<std::size_t>(width) * layout.point_step)
    throw Error(fmt::format("frame view: rows of {} bytes cannot hold {} points of {} bytes", row_step_, width,
                            layout.point_step));
  if (!data_ && size() > 0) throw Error(fmt::format("frame view: no memory for {} x {} points", width, height));
}

FrameView::FrameView(const Frame& frame)
    : W_T_S(frame.W_T_S), source(frame.source), stamp(frame.stamp), intrinsics(frame.intrinsics),
      data_(reinterpret_cast<const std::byte*>(frame.points.data())) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "a Frame's points are packed floats");
  // A frame whose width x height disagrees with its points (built by hand) is read as its points.
  const bool shaped = static_cast<std::size_t>(frame.width) * frame.height == frame.points.size();
  width_ = shaped ? frame.width : static_cast<std::uint32_t>(frame.points.size());
  height_ = shaped ? frame.height : 1;
  row_step_ = static_cast<std::size_t>(width_) * layout_.point_step;
}

FrameView::FrameView(const std::vector<Eigen::Vector3f>& points)
    : data_(reinterpret_cast<const std::byte*>(points.data())), width_(static_cast<std::uint32_t>(points.size())) {
  row_step_ = static_cast<std::size_t>(width_) * layout_.point_step;
}

bool FrameView::packed() const {
  return layout_.point_step == 3 * sizeof(float) && layout_.x_offset == 0 && layout_.y_offset == sizeof(float) &&
         layout_.z_offset == 2 * sizeof(float);
}

Frame to_frame(const FrameView& view) {
  Frame f;
  f.points.reserve(view.size());
  for (std::size_t i = 0; i < view.size(); ++i) f.points.push_back(view.point(i));
  f.width = view.width();
  f.height = view.height();
  if (view.W_T_S) f.W_T_S = *view.W_T_S;
  f.stamp = view.stamp;
  f.source = std::string(view.source);
  f.intrinsics = view.intrinsics;
  return f;
}

}  // namespace cbostm
