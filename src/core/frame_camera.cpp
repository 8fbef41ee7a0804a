#include <cbostm/core/frame_camera.hpp>

#include <cbostm/core/intrinsics_estimate.hpp>

namespace cbostm {

std::optional<PinholeIntrinsics> frame_camera(const FrameView& frame) {
  if (!frame.organised()) return std::nullopt;
  if (const auto& K = frame.intrinsics;
      K && K->width == frame.width() && K->height == frame.height() && K->fx > 0.0 && K->fy > 0.0)
    return K;
  return estimate_intrinsics(frame);
}

}  // namespace cbostm
