#pragma once
// The rigid symmetries of a model: a box fits as well turned half a turn about its axes, so poses
// that differ by one are the same answer.
#include <Eigen/Geometry>

#include <vector>

namespace cbostm {

// The proper rotations about O's origin among the 23 non-trivial ones that map O's axes onto
// themselves (turns by multiples of 90 deg: all a box-like model in its own frame can have) under
// which the model cloud maps onto itself: every point has a model point within `tolerance` after
// the turn, for at least `share` of the points. For a model sampled evenly over its faces (e.g. a
// box centred on O: the three half turns). Empty below 10 points.
[[nodiscard]] std::vector<Eigen::Isometry3d> model_symmetries(const std::vector<Eigen::Vector3f>& points_in_O,
                                                              double tolerance = 0.006, double share = 0.99);

}  // namespace cbostm
