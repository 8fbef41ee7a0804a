#include <cbostm/core/frame_camera.hpp>

#include <cbostm/core/intrinsics_estimate.hpp>

#include <algorithm>
#include <cmath>

namespace cbostm {
namespace {

bool fits(const PinholeIntrinsics& K, const FrameView& frame) {
  return K.width == frame.width() && K.height == frame.height() && K.fx > 0.0 && K.fy > 0.0 && std::isfinite(K.fx) &&
         std::isfinite(K.fy) && std::isfinite(K.cx) && std::isfinite(K.cy);
}

// The two cameras put every pixel of the image within half a pixel of each other: checked at the
// corners, where a difference of focal length shows most.
bool agree(const PinholeIntrinsics& a, const PinholeIntrinsics& b) {
  for (const double u : {0.0, a.width - 1.0})
    for (const double v : {0.0, a.height - 1.0}) {
      // The ray of pixel (u, v) under a, projected by b.
      const double x = (u - a.cx) / a.fx, y = (v - a.cy) / a.fy;
      if (std::abs(b.fx * x + b.cx - u) > 0.5 || std::abs(b.fy * y + b.cy - v) > 0.5) return false;
    }
  return true;
}

}  // namespace

std::optional<PinholeIntrinsics> frame_camera(const FrameView& frame) {
  if (!frame.organised()) return std::nullopt;
  const std::optional<PinholeIntrinsics> estimated = estimate_intrinsics(frame);
  if (const auto& given = frame.intrinsics; given && fits(*given, frame)) {
    // A frame too empty to estimate from (a blocker nearer than the sensor's range returns
    // nothing) keeps the camera it was given; a frame whose points follow another camera (the
    // intrinsics of another mode or a registered cloud) is read by the one its points follow.
    if (!estimated || agree(*given, *estimated)) return given;
  }
  return estimated;
}

}  // namespace cbostm
