#pragma once
// Scene builders for the objects a patrol robot inspects, and for the things around them.
//
// Wall-mounted objects (door, window, extinguisher) are built in their wall frame F: origin on the
// corridor-side face of the wall at floor level, x along the wall (to the right as seen from the
// corridor), y into the wall (away from the robot), z up. The building itself leaves the openings
// (see add_wall). Free-standing objects are built in their object frame O (see each builder).
#include <cbostm/synth/scene.hpp>

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace cbostm::synth {

// A straight wall from W_T_F's origin along its x axis, its corridor face at y = 0 of that frame,
// with rectangular openings (x0, x1, z0, z1 in the same frame). All pieces share one surface id.
struct Opening {
  double x0, x1, z0, z1;
};
void add_wall(Scene& scene, const Eigen::Isometry3d& W_T_F, double length, double height, double thickness,
              const std::vector<Opening>& openings, Material m = materials::wall);

struct DoorGeometry {
  double width = 0.90;   // [m] clear opening, x in [-width/2, width/2] of F
  double height = 2.10;  // [m]
  double wall_thickness = 0.15;
  bool hinge_left = true;  // as seen from the corridor
};
// The frame (jambs, head, architrave) and the leaf opened by opening_deg (0 = closed, up to 90),
// swinging away from the corridor into the room behind, with lever handles on both faces.
void add_door(Scene& scene, const Eigen::Isometry3d& W_T_F, double opening_deg, const DoorGeometry& g = {});
// The leaf frame O: origin on the hinge axis at floor level, x along the closed leaf towards the
// latch, z up; the leaf occupies x in [0, width - 0.1], y in [-0.04, 0] of O (its corridor face at
// y = -0.04). W_T_O = W_T_F * T(hinge) * Rz(+-opening) (+ for a left hinge).
[[nodiscard]] Eigen::Isometry3d door_leaf_pose(const Eigen::Isometry3d& W_T_F, double opening_deg,
                                               const DoorGeometry& g = {});
[[nodiscard]] Opening door_opening(const DoorGeometry& g = {});

struct WindowGeometry {
  double width = 1.20;   // [m] opening in the wall, x in [-width/2, width/2] of F
  double height = 1.20;  // [m]
  double sill = 0.90;    // [m] height of the opening's bottom
};
// Opening angle of one casement sash (0 = closed, up to 90), swinging into the corridor.
struct Sash {
  bool open = false;
  double angle_deg = 0.0;
};
// One window of two side-hung sashes (left hinged on the left, right on the right) with glass
// that returns nothing, in a fixed frame, with an interior sill board and a handle.
void add_window(Scene& scene, const Eigen::Isometry3d& W_T_F, const Sash& left, const Sash& right,
                const WindowGeometry& g = {});
[[nodiscard]] Opening window_opening(const WindowGeometry& g = {});

// A 6 kg extinguisher (body 0.16 m across, 0.50 m tall, bottom at 0.80 m) on its wall bracket at
// x = 0 of F. The bracket stays when the extinguisher is missing.
void add_extinguisher(Scene& scene, const Eigen::Isometry3d& W_T_F, bool present);

// A cardboard box: O at its centre, axes along its edges, `size` the edge lengths.
void add_carton(Scene& scene, const Eigen::Isometry3d& W_T_O, const Eigen::Vector3d& size,
                Material m = materials::cardboard);
// A four-legged chair: O on the floor below the seat centre, x towards the front, z up; legs of
// 28 mm tubes. back_top is the height of the backrest's top edge.
void add_chair(Scene& scene, const Eigen::Isometry3d& W_T_O, double back_top = 0.92,
               Material seat = materials::fabric_dark, Material legs = materials::metal);
// A standing person: O on the floor between the feet, x the way they face, z up.
void add_person(Scene& scene, const Eigen::Isometry3d& W_T_O, double height, Material clothes);
// A tall bin: O on the floor at its centre.
void add_bin(Scene& scene, const Eigen::Isometry3d& W_T_O, double radius, double height, Material m);

// Lowest z of the scene's primitives (boxes by their corners, cylinders by their rims), to set
// things down on the floor after turning them.
[[nodiscard]] double lowest_z(const Scene& scene);

}  // namespace cbostm::synth
