#pragma once
// What pose evaluation needs from the simulator besides the truth: a model cloud of each object that
// has a truth pose (in the truth's object frame O), and the hinge axis of each door in the world.
// Built from the same solids the renderer draws (objects.hpp), so the model is exact.
#include <cbostm/match/site.hpp>
#include <cbostm/synth/scene.hpp>
#include <cbostm/synth/world.hpp>

#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace cbostm::synth {

struct SurfaceSamples {
  std::vector<Eigen::Vector3f> points;   // [m]
  std::vector<Eigen::Vector3f> normals;  // unit, out of the solid, one per point
};

// Points on every face of every primitive of `scene`, about `spacing` metres apart (boxes on a grid
// per face, cylinders on rings over the side and both caps, spheres on a Fibonacci spiral), each with
// its face's outward normal, moved into another frame by O_T_W. Samples inside another primitive or
// within 1 mm of it (faces in contact) are left out: they are not on the surface of the union.
// Throws cbostm::Error for spacing <= 0.
[[nodiscard]] SurfaceSamples sample_surface_with_normals(
    const Scene& scene, double spacing = 0.005, const Eigen::Isometry3d& O_T_W = Eigen::Isometry3d::Identity());

// The points of sample_surface_with_normals.
[[nodiscard]] std::vector<Eigen::Vector3f> sample_surface(const Scene& scene, double spacing = 0.005,
                                                          const Eigen::Isometry3d& O_T_W = Eigen::Isometry3d::Identity());

struct ReferenceModel {
  std::vector<Eigen::Vector3f> points;                       // [m] in O
  std::vector<Eigen::Vector3f> normals;                      // unit, in O, out of the solid, one per point
  Eigen::Isometry3d W_T_O = Eigen::Isometry3d::Identity();  // the reference pose
};

// The model of an object whose truth carries a pose, in the truth's frame O:
//   door:  the leaf and its handles (not the frame), O on the hinge axis at floor level
//          (door_leaf_pose); W_T_O = the closed leaf, so the opening angle is 0 there;
//   box:   the 0.40 x 0.30 x 0.25 m carton, O at its centre; W_T_O = upright at the nominal place;
//   chair: O on the floor below the seat centre; W_T_O = upright at the nominal place (W_T_F).
// nullopt for models without a truth pose (window, extinguisher).
[[nodiscard]] std::optional<ReferenceModel> reference_model(const ObjectSetup& object, double spacing = 0.005);

// The world-frame hinge of a door leaf, oriented so that opening the door is a positive turn about
// it (the truth's `angle`); nullopt for other models.
[[nodiscard]] std::optional<Hinge> object_hinge(const ObjectSetup& object);

}  // namespace cbostm::synth
