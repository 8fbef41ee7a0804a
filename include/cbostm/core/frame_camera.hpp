#pragma once
// The pinhole camera of an organised frame: the one its source gave, or one estimated from the
// points themselves.
#include <cbostm/core/frame_view.hpp>
#include <cbostm/core/pinhole.hpp>

#include <optional>

namespace cbostm {

// For an organised frame: `frame.intrinsics` (the camera the source gave: a depth image's, or the
// robot's sensor entry in the site file) when it has the frame's size and agrees with the camera
// estimated from the points (estimate_intrinsics, intrinsics_estimate.hpp) to half a pixel, or
// nothing could be estimated (a frame nearly without returns); otherwise the estimated camera.
// nullopt for an unorganised frame, or one without a given camera whose points do not follow one.
[[nodiscard]] std::optional<PinholeIntrinsics> frame_camera(const FrameView& frame);

}  // namespace cbostm
