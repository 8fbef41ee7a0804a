#pragma once
// Realistic organised frames made in code for the core tests: a pinhole depth camera looking at
// axis-aligned boxes, with depth noise growing with z^2, random missing returns and dropouts.
#include <cbostm/core/frame.hpp>

#include <Eigen/Geometry>
#include <random>
#include <vector>

namespace cbostm::test {

struct Box {
  Eigen::Vector3d min, max;  // world frame
};

struct Camera {
  int width = 640;
  int height = 480;
  double fx = 554.3, fy = 554.3;  // 60 deg horizontal field of view
  double min_range = 0.6, max_range = 8.0;
  double noise_at_1m = 0.0014;  // sigma = noise_at_1m * z^2 [m]
  double dropout = 0.05;        // share of pixels with no return
};

// Optical frame (z forward, x right, y down) of a camera at `eye` looking at `target`, world z up.
[[nodiscard]] Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

// Renders the boxes; points in the sensor frame, NaN where nothing was hit or the return dropped.
// Frame::W_T_S is set to W_T_S.
[[nodiscard]] Frame render_boxes(const std::vector<Box>& boxes, const Eigen::Isometry3d& W_T_S, const Camera& camera,
                                 std::uint64_t seed);

}  // namespace cbostm::test
