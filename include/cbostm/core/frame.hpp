#pragma once
// A depth frame as it comes off disk or out of the simulator.
#include <cbostm/core/pinhole.hpp>

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cbostm {

struct Frame {
  // Points in the sensor frame S, row-major when organised (height > 1); NaN where the sensor
  // had no return. Kept as floats: that is what depth cameras deliver and what PCD stores.
  std::vector<Eigen::Vector3f> points;
  // Normals are in the frame of the points, as the file stores them (not renormalised; a normal
  // with a non-finite component reads as NaN in all three).
  std::vector<Eigen::Vector3f> normals;  // empty = none; else one unit normal per point (PCD normal_x/y/z, PLY nx/ny/nz)
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  // Pose of the sensor in the world: p_W = W_T_S * p_S. From the PCD VIEWPOINT; identity means the
  // points are already in the world frame.
  Eigen::Isometry3d W_T_S = Eigen::Isometry3d::Identity();
  // Time of capture, seconds since the Unix epoch, when the file says so.
  std::optional<double> stamp;
  // Where the frame came from, for messages.
  std::string source;
  // The camera whose pixels the points are, when the source says (a depth image and its
  // intrinsics, a simulated frame); organised frames without it have theirs estimated.
  std::optional<PinholeIntrinsics> intrinsics;

  [[nodiscard]] bool organised() const { return height > 1; }
  [[nodiscard]] std::size_t size() const { return points.size(); }
};

}  // namespace cbostm
