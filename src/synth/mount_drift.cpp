#include <cbostm/synth/mount_drift.hpp>

#include "dataset_io.hpp"
#include "seed.hpp"

#include <cmath>
#include <random>
#include <string>

namespace cbostm::synth {

Eigen::Isometry3d drifted_mount(const RobotSetup& robot, std::uint64_t seed, const MountDrift& drift, double progress) {
  // One direction per robot and seed, so that a robot drifts the same way through train and test.
  std::mt19937_64 rng(mix_seed(seed, detail::text_hash("mount-drift/" + robot.name)));
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::Vector3d dt(gauss(rng), gauss(rng), gauss(rng));
  Eigen::Vector3d dr(gauss(rng), gauss(rng), gauss(rng));
  dt.normalize();
  dr.normalize();
  Eigen::Isometry3d mount = robot.R_T_S_true;
  mount.translation() += progress * drift.xyz * dt;
  // Rotated in the robot frame about the sensor's own centre: a camera tilting on its bracket.
  mount.linear() = Eigen::AngleAxisd(progress * drift.rpy_deg * M_PI / 180.0, dr).toRotationMatrix() * mount.linear();
  return mount;
}

}  // namespace cbostm::synth
