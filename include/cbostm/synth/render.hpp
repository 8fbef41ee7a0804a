#pragma once
// Rendering a depth frame: ray casting of the scene from the sensor's true pose, then the sensor
// model (projector shadows, weak returns, thin structures, edge dropouts and flying pixels, random
// misses, disparity noise and quantisation).
#include <cbostm/core/frame.hpp>
#include <cbostm/synth/scene.hpp>
#include <cbostm/synth/sensor_model.hpp>

#include <Eigen/Geometry>
#include <random>
#include <vector>

namespace cbostm::synth {

// An organised width x height frame in the optical frame of the sensor (z forward, x right, y down),
// row-major, NaN where nothing came back. Frame::W_T_S is set to W_T_S_true; a caller simulating
// localisation error overwrites it with the pose the robot believes. Deterministic for a given
// generator state.
[[nodiscard]] Frame render(const Scene& scene, const Eigen::Isometry3d& W_T_S_true, const SensorModel& sensor,
                           std::mt19937_64& rng);

// The exact optical-axis depth of each pixel [m] (NaN where the ray hits nothing or glass, or lies
// outside the sensor's range), before any sensor effect. For tests and previews.
[[nodiscard]] std::vector<float> render_exact_depth(const Scene& scene, const Eigen::Isometry3d& W_T_S_true,
                                                    const SensorModel& sensor);

}  // namespace cbostm::synth
