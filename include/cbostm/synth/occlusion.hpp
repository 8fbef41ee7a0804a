#pragma once
// Occluders on the line of sight: where the thing in front of an obstructed extinguisher stands,
// and how much of the area it hides from the sensor, measured by ray casting.
//
//   const std::vector<AreaRay> seen = area_rays(scene, area, W_T_S, sensor);  // without the occluder
//   double share = hidden_share(seen, occluder_scene);                       // 0..1
#include <cbostm/core/area.hpp>
#include <cbostm/synth/scene.hpp>
#include <cbostm/synth/sensor_model.hpp>

#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

namespace cbostm::synth {

enum class OccluderPlacement {
  // Its back 0.04-0.25 m from the wall and its front inside the sample site's area (the seed's
  // behaviour, kept so that earlier figures reproduce).
  in_area,
  // Anywhere between the robot's stop and the object, min_distance..max_distance from the wall,
  // with the lateral offset drawn so that it hides 20-100 % of the area.
  line_of_sight,
};
[[nodiscard]] const char* to_string(OccluderPlacement p);  // "in-area", "line-of-sight"
// Throws cbostm::Error for another name.
[[nodiscard]] OccluderPlacement occluder_placement_from_string(const std::string& name);

struct OccluderOptions {
  OccluderPlacement placement = OccluderPlacement::in_area;
  // line_of_sight: [m] from the wall face to the occluder's side nearest the wall. 0.2-0.6 m is the
  // held-out set of issue 15; up to 1.5 m (the stop is 2.4 m out) when asked.
  double min_distance = 0.2;
  double max_distance = 0.6;
  double min_hidden_share = 0.2;  // positions hiding less are drawn again
  int attempts = 40;              // at most; then the position that hid the most

  // Throws cbostm::Error unless 0 <= min_distance <= max_distance <= kMaxOccluderDistance.
  void validate() const;
};
inline constexpr double kMaxOccluderDistance = 1.5;

// A pixel ray whose first hit lies inside the area: the sensor's origin, unit direction and the
// distance to that hit, all in the world frame.
struct AreaRay {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;
  double t = 0.0;
};

// The rays of the area's visible surface: every pixel whose exact first hit (render_exact_depth:
// no sensor effects, nothing from glass or outside the range) lies inside the area box.
[[nodiscard]] std::vector<AreaRay> area_rays(const Scene& scene, const AreaBox& area, const Eigen::Isometry3d& W_T_S,
                                             const SensorModel& sensor);

// The share of those rays that hit the occluder before their hit: what a second ray cast of the
// scene with the occluder added would see in front of the area. NaN for no rays.
[[nodiscard]] double hidden_share(const std::vector<AreaRay>& rays, const Scene& occluder);

// The reach of the scene's primitives along the unit direction n: max over its points of n . p.
[[nodiscard]] double support(const Scene& scene, const Eigen::Vector3d& n);

// An occluder of that kind (box | bin | chair | person) with its random size and colour, in a frame
// L whose origin is on the floor below its middle, axes those of the wall frame F (x along the wall,
// y towards it, z up); a chair turns its back to the wall.
[[nodiscard]] Scene occluder_shape(const std::string& kind, std::mt19937_64& rng);

struct PlacedOccluder {
  Scene scene;                    // the occluder in the world
  double distance = 0.0;          // [m] wall face to its side nearest the wall
  double hidden_share = 0.0;      // measured, 0..1
  int attempts = 0;
};

// Places `shape` (occluder_shape) between the sensor at W_T_S and the area of the wall object at
// W_T_F: its distance from the wall drawn from the options, its lateral offset so that it overlaps
// the area as seen from the sensor; positions that hide less than min_hidden_share of the area's
// visible surface in `scene`, or that stand in the building's furniture, are drawn again.
[[nodiscard]] PlacedOccluder place_on_line_of_sight(const Scene& scene, const Scene& building, const Scene& shape,
                                                    const Eigen::Isometry3d& W_T_F, const AreaBox& area,
                                                    const Eigen::Isometry3d& W_T_S, const SensorModel& sensor,
                                                    const OccluderOptions& options, std::mt19937_64& rng);

}  // namespace cbostm::synth
