#include <cbostm/core/rotation.hpp>

#include <gtest/gtest.h>

#include <random>

namespace {

TEST(Pose, RpyIsZYXInDegrees) {
  // yaw 90: x goes to y.
  const Eigen::Matrix3d R = cbostm::rotation_from_rpy_deg({0, 0, 90});
  EXPECT_TRUE((R * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  // roll applied first, then pitch, then yaw: R = Rz Ry Rx.
  const Eigen::Matrix3d Rx = cbostm::rotation_from_rpy_deg({30, 0, 0});
  const Eigen::Matrix3d Ry = cbostm::rotation_from_rpy_deg({0, 20, 0});
  const Eigen::Matrix3d Rz = cbostm::rotation_from_rpy_deg({0, 0, -40});
  EXPECT_TRUE(cbostm::rotation_from_rpy_deg({30, 20, -40}).isApprox(Rz * Ry * Rx, 1e-12));
}

TEST(Pose, RpyRoundTripsAwayFromGimbalLock) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-179.0, 179.0);
  std::uniform_real_distribution<double> pitch(-89.0, 89.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d rpy(angle(rng), pitch(rng), angle(rng));
    const Eigen::Vector3d back = cbostm::rpy_deg_from_rotation(cbostm::rotation_from_rpy_deg(rpy));
    EXPECT_NEAR(cbostm::rotation_angle_deg(cbostm::rotation_from_rpy_deg(rpy), cbostm::rotation_from_rpy_deg(back)), 0.0, 1e-4);
    EXPECT_TRUE(back.isApprox(rpy, 1e-6)) << rpy.transpose() << " -> " << back.transpose();
  }
}

TEST(Pose, GimbalLockStillGivesTheSameRotation) {
  const Eigen::Matrix3d R = cbostm::rotation_from_rpy_deg({25, 90, 10});
  EXPECT_NEAR(cbostm::rotation_angle_deg(R, cbostm::rotation_from_rpy_deg(cbostm::rpy_deg_from_rotation(R))), 0.0, 1e-4);
}

TEST(Pose, RotationAngleBetween) {
  EXPECT_NEAR(cbostm::rotation_angle_deg(cbostm::rotation_from_rpy_deg({0, 0, 10}), cbostm::rotation_from_rpy_deg({0, 0, 41})), 31.0, 1e-9);
  EXPECT_NEAR(cbostm::rotation_angle_deg(Eigen::Matrix3d::Identity(), cbostm::rotation_from_rpy_deg({180, 0, 0})), 180.0, 1e-6);
}

}  // namespace
