#pragma once
// What a pose is estimated against: a cloud of the object in its own frame O, the world pose it
// stands for, and the rigid symmetries that leave it unchanged. Method and conventions in docs/pose.md.
#include <cbostm/core/frame.hpp>

#include <Eigen/Geometry>

#include <filesystem>
#include <string>
#include <vector>

namespace cbostm {

struct PoseReference {
  std::vector<Eigen::Vector3f> points;   // [m] in O
  std::vector<Eigen::Vector3f> normals;  // unit, in O, one per point; empty = estimated from the points
  // Normals point out of the solid (models do; estimated ones do not). Then a point seen from the
  // sensor may only match a surface that faces the sensor, which tells the front of a box from its back.
  bool outward_normals = false;
  // Where O stood in the world when the reference was recorded (or the nominal pose of a model).
  // Of several equally good poses of a symmetric object the one closest to this is reported; for a
  // hinged object with the leaf closed it defines 0 deg.
  Eigen::Isometry3d W_T_O = Eigen::Isometry3d::Identity();
  // Isometries S of O with S(model) = model (the identity is implied): W_T_O and W_T_O * S fit equally.
  std::vector<Eigen::Isometry3d> symmetries;
  std::string source;  // for messages
};

// The surface of a box sampled every `spacing` metres with exact normals, O at the box centre and
// its axes along the edges of lengths `size`. O_T_B places the box in O when O is not its centre
// (a door leaf hinged at one edge). Symmetries: the half turns about the box axes, plus the quarter
// turns about an axis whose two other edges are equally long (24 rotations for a cube).
[[nodiscard]] PoseReference box_reference(const Eigen::Vector3d& size, double spacing = 0.005,
                                          const Eigen::Isometry3d& W_T_O = Eigen::Isometry3d::Identity(),
                                          const Eigen::Isometry3d& O_T_B = Eigen::Isometry3d::Identity());

// A recorded reference: cropped points in the world frame (as `cboscan record --reference` stores
// them), moved into O by W_T_O^-1. A recording sees one side only; normals are estimated. No symmetries.
[[nodiscard]] PoseReference reference_from_world_points(const std::vector<Eigen::Vector3f>& world_points,
                                                        const Eigen::Isometry3d& W_T_O, std::string source = {});

// A model file (.pcd or .ply) whose points are already in O; NaN points are dropped. Throws
// cbostm::Error naming the file when it cannot be read or holds fewer than 10 points.
// A cloud already read whose points are in O (NaN points dropped); throws below 10 points.
[[nodiscard]] PoseReference reference_from_cloud(const Frame& cloud_in_O, const Eigen::Isometry3d& W_T_O);

[[nodiscard]] PoseReference read_reference_cloud(const std::filesystem::path& path,
                                                 const Eigen::Isometry3d& W_T_O = Eigen::Isometry3d::Identity());

}  // namespace cbostm
