#pragma once
// Model references from the simulator's own solids: the surfaces of a scene's boxes and cylinders
// sampled on a grid, with exact normals. The chair and door leaf references of the pose tests.
#include <cbostm/pose/pose_reference.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/synth/render.hpp>
#include <cbostm/synth/scene.hpp>
#include <cbostm/synth/world.hpp>

#include <cstdint>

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

// A door of the simulated hall as the pose tests use it: the leaf reference at the door's closed
// pose, the hinge through it, and that closed state.
struct HingedDoor {
  PoseReference reference;
  Hinge hinge;
  synth::ObjectState closed;
  // The closed state turned `angle_deg` about the hinge, labelled with the nearest of the door's labels.
  [[nodiscard]] synth::ObjectState opened(const synth::ObjectSetup& door, double angle_deg) const;
};
[[nodiscard]] HingedDoor hinged_door(const synth::ObjectSetup& door);

// One frame of `object` in `state`, the robot picked by the seed, as the simulator renders it.
[[nodiscard]] synth::SynthFrame render_state(const synth::World& world, const synth::ObjectSetup& object,
                                             const synth::ObjectState& state, std::uint64_t seed,
                                             const synth::SensorModel& sensor = {});

}  // namespace cbostm::test
