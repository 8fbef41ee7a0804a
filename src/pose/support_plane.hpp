#pragma once
// The floor under an object leaks into the bottom of its crop (depth noise at 3 m is ~1.3 cm, in
// steps of ~2.7 cm), and a model laid flat can "explain" those points better than the upright truth.
// This finds that support surface (and drops it, if asked): the densest 1 cm height band among the lowest 10 cm of
// the crop (world z up), kept only when its points spread wider than the object itself can.
#include <Eigen/Core>

#include <optional>
#include <vector>

namespace cbostm::pose_detail {

// The height of the support band [m] when it holds at least 5 % of the points and spans more than
// `object_diameter` [m] in x-y; with `drop`, the points up to 2.5 cm above it are removed and
// `dropped` counts them.
std::optional<double> find_support_plane(std::vector<Eigen::Vector3d>& points, double object_diameter, bool drop,
                                         std::size_t& dropped);

}  // namespace cbostm::pose_detail
