#pragma once
// The pinhole camera an organised frame was made with, read off its own points: a depth camera's
// driver computes x = (u - cx) z / fx and y = (v - cy) z / fy for pixel (u, v), so u is affine in
// x / z and v in y / z, with fx, cx and fy, cy as slope and offset.
#include <cbostm/core/frame_view.hpp>
#include <cbostm/core/pinhole.hpp>

#include <optional>

namespace cbostm {

// Least squares of u against x / z and of v against y / z over a sparse grid of pixels (40 x 30,
// 160 x 120 when fewer than 50 of those hold a point), about 10 us per frame. nullopt when
// the frame is not such an image, so that its pixels say nothing about where a point lies:
// unorganised (height 1), fewer than 50 valid samples (or all in one row or column), fx or fy not
// positive, or any sample more than 0.5 px off the fitted camera (a cloud registered into another
// frame, moved, merged or undistorted). The result has the frame's width and height.
[[nodiscard]] std::optional<PinholeIntrinsics> estimate_intrinsics(const FrameView& frame);

}  // namespace cbostm
