#pragma once
// A robot's camera mount wandering from its fixed bias over a dataset, as a loosening screw or a
// knock would move it: linearly in generation order from the first frame (no drift) to the last
// (the full amount), each robot in its own direction drawn from the dataset's seed.
#include <cbostm/synth/world.hpp>

#include <Eigen/Geometry>
#include <cstdint>

namespace cbostm::synth {

struct MountDrift {
  double xyz = 0.0;      // [m] total translation
  double rpy_deg = 0.0;  // [deg] total rotation, about the sensor's centre
  [[nodiscard]] bool any() const { return xyz != 0.0 || rpy_deg != 0.0; }
};

// The mount R_T_S that `robot` renders with at `progress` (0 = first frame, 1 = last) of a
// dataset made with `seed`: its R_T_S_true moved by progress * drift.
[[nodiscard]] Eigen::Isometry3d drifted_mount(const RobotSetup& robot, std::uint64_t seed, const MountDrift& drift,
                                              double progress);

}  // namespace cbostm::synth
