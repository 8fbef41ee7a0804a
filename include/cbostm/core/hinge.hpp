#pragma once
// A hinged object (door leaf, window sash): the axis it turns about and, optionally, the opening
// each of its labels stands for. Geometry of the site, shared by the matching (which labels) and
// the pose (which angle); it depends on neither.
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cbostm {

struct Hinge {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // [m] a point on the axis, world frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit direction, world frame; opening is positive about it
  // The opening [deg] each label stands for (site file `hinge.angles`), in the file's order. With
  // them, a measured opening angle decides the label: the one whose angle is nearest.
  std::vector<std::pair<std::string, double>> angles;
  // The label whose angle is nearest `deg` (the first on a tie); nullopt without `angles`.
  [[nodiscard]] std::optional<std::string> label_at(double deg) const;
};

}  // namespace cbostm
