#pragma once
// A hinged leaf's opening angle measured against the wall it is hung in, both seen in the same frame.
// The hinge-constrained fit places the leaf against the hinge of the site file, so an error in the
// robot's believed pose (1.5 deg of heading moves a door at 3 m by 8 cm) becomes angle error. The
// angle between two planes seen in one frame does not move with the frame: the wall beside and
// above the leaf (beyond its reach) and the leaf itself are each fitted as a plane through the
// hinge's direction, and the angle between them is the opening.
#include <cbostm/match/site.hpp>

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace cbostm::pose_detail {

// The closed leaf, in the hinge's terms, from the reference's points placed at the closed pose.
struct LeafGeometry {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // on the hinge axis
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit
  Eigen::Vector3d along = Eigen::Vector3d::UnitX();  // unit, from the hinge across the closed leaf (normal to axis)
  double reach = 0.0;       // [m] farthest leaf point from the axis
  double low = 0.0, high = 0.0;  // [m] extent along the axis, from `point`
};

// nullopt when the closed leaf's points do not reach away from the axis (under 10 cm).
[[nodiscard]] std::optional<LeafGeometry> leaf_geometry(const std::vector<Eigen::Vector3d>& closed_leaf_world,
                                                        const Hinge& hinge);

struct WallAngle {
  double angle_deg = 0.0;        // turn from the wall's direction to the leaf's about the axis
  std::size_t wall_points = 0;   // inliers of each plane
  std::size_t leaf_points = 0;
  double leaf_fitness = 0.0;     // share of the leaf region's points on the leaf's plane
};

struct WallMeasurement {
  std::optional<WallAngle> angle;  // nullopt: see `why`
  // The wall is seen but its leaf's region is mostly something else (a person, a box in front of
  // it): then no fit of the leaf there is to be trusted either.
  bool leaf_hidden = false;
  std::string why;
};

// The opening angle of the leaf in `world_points` (a crop of the area, world frame, thinned); no
// angle when the wall or the leaf is not seen well enough (fewer than 60 points on either plane, a
// wall more than 20 deg off the closed leaf, or under 35 % of the leaf region's points on the leaf's
// plane). Deterministic.
[[nodiscard]] WallMeasurement hinge_wall_angle(const std::vector<Eigen::Vector3d>& world_points, const LeafGeometry& leaf);

}  // namespace cbostm::pose_detail
