#pragma once
// Model references from the simulator's own solids: the surfaces of a scene's boxes and cylinders
// sampled on a grid, with exact normals. The chair and door leaf references of the pose tests.
#include <cbostm/pose_reference.hpp>
#include <cbostm/synth/scene.hpp>

#include <Eigen/Geometry>

namespace cbostm::test {

// Points and normals of every box and cylinder of `scene` (spheres are skipped), moved by O_T_W.
// `keep` filters primitives by their centre in O; all are kept when it is empty.
[[nodiscard]] PoseReference sample_scene(const synth::Scene& scene, double spacing,
                                         const Eigen::Isometry3d& O_T_W = Eigen::Isometry3d::Identity(),
                                         bool (*keep)(const Eigen::Vector3d& centre_O) = nullptr);

// The chair of synth::add_chair in its frame O (floor below the seat centre, x forward, z up).
[[nodiscard]] PoseReference chair_reference(double spacing = 0.005);
// The leaf and handles of synth::add_door in the leaf frame O of synth::door_leaf_pose.
[[nodiscard]] PoseReference door_leaf_reference(bool hinge_left, double spacing = 0.005);

}  // namespace cbostm::test
