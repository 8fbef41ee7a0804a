#pragma once
// Ray-primitive tests in the primitive's own frame, shared by cast_ray and the renderer (which
// moves the ray origin into each primitive's frame once per frame, not once per pixel).
#include <cbostm/synth/scene.hpp>

#include <Eigen/Core>

namespace cbostm::synth::detail {

// Nearest t in (0, t_max) where origin + t * dir (both in the primitive frame, dir of unit length)
// enters the solid; writes the outward normal there in the primitive frame. False when it misses.
bool intersect_local(Shape shape, const Eigen::Vector3d& half, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                     double t_max, double& t, Eigen::Vector3d& normal);

}  // namespace cbostm::synth::detail
