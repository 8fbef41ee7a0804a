#pragma once
// The pieces static registration is made of: the shell points of a frame, a reference prepared
// for lookups, and the robust point-to-plane fit that moves the first onto the second only in the
// directions the static part constrains. Coordinates are the world's axes with the origin at the
// area's centre (L), so that rotations turn about the area.
#include <cbostm/pose/static_registration.hpp>

#include "surface_lookup.hpp"

#include <Eigen/Geometry>

#include <vector>

namespace cbostm::pose_detail {

// Throws cbostm::Error naming the option that cannot work (a voxel of 0, no iterations, ...).
void check_options(const RegistrationOptions& options);

struct VoxelKeyHash {
  std::size_t operator()(const Eigen::Vector3i& k) const {
    return (static_cast<std::size_t>(k.x()) * 73856093u) ^ (static_cast<std::size_t>(k.y()) * 19349663u) ^
           (static_cast<std::size_t>(k.z()) * 83492791u);
  }
};

// The frame's points, seen from W_T_S, inside the area grown by `reach` and outside the area
// grown by options.gap, in L, thinned to one per options.voxel.
[[nodiscard]] std::vector<Eigen::Vector3d> shell_points(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                                        const AreaBox& area, double reach,
                                                        const RegistrationOptions& options);

struct StaticTarget {
  std::vector<Eigen::Vector3d> points;   // L
  std::vector<Eigen::Vector3d> normals;  // L, unit
  SurfaceLookup lookup;
};
[[nodiscard]] StaticTarget prepare_target(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals,
                                          const RegistrationOptions& options);

// A small motion x' = x + w x x + v as (w, v), and the information (inverse covariance) of one.
using Twist = Eigen::Matrix<double, 6, 1>;
using Information = Eigen::Matrix<double, 6, 6>;
[[nodiscard]] Twist twist_of(const Eigen::Isometry3d& C);
[[nodiscard]] Eigen::Isometry3d motion_of(const Twist& xi);

// What is known of the correction before the frame's points are looked at, in L, and where the
// sensor is (the bounds apply to its motion).
struct LocalPrior {
  Twist xi = Twist::Zero();
  Information information = Information::Zero();
  Eigen::Vector3d sensor = Eigen::Vector3d::Zero();  // L
};
// xi_S = adjoint(S_T_L) * xi_L: a motion in L seen in S.
[[nodiscard]] Information adjoint(const Eigen::Isometry3d& S_T_L);
// A prior given in the sensor frame (the believed pose, or a robot's mount estimate) in L.
[[nodiscard]] LocalPrior local_prior(const Eigen::Isometry3d& L_T_S, const Twist& xi_S, const Information& information_S);

struct StaticFit {
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();  // in L: aligned = correction * point
  Information information = Information::Zero();                // of the points alone, in L
  double fitness = 0.0;
  double rmse = 0.0;
  int fixed_directions = 0;  // directions the points fix better than the prior
  bool within_bounds = true;
};
// The most likely correction given the points and `prior`.
[[nodiscard]] StaticFit fit_static(const StaticTarget& target, const std::vector<Eigen::Vector3d>& points,
                                   const RegistrationOptions& options, const LocalPrior& prior);

}  // namespace cbostm::pose_detail
