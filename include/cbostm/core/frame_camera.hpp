#pragma once
// The pinhole camera of an organised frame: the one its source gave, or one estimated from the
// points themselves.
#include <cbostm/core/frame_view.hpp>
#include <cbostm/core/pinhole.hpp>

#include <optional>

namespace cbostm {

// `frame.intrinsics` when it fits the frame (same width and height, positive focal lengths);
// otherwise, for an organised frame, estimate_intrinsics(frame) (intrinsics_estimate.hpp); nullopt for an
// unorganised frame, or one whose points do not follow a pinhole camera.
[[nodiscard]] std::optional<PinholeIntrinsics> frame_camera(const FrameView& frame);

}  // namespace cbostm
