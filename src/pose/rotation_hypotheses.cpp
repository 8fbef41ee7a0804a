#include "rotation_hypotheses.hpp"

#include <cmath>
#include <numbers>

namespace cbostm::pose_detail {

std::vector<Eigen::Matrix3d> spread_rotations(int n) {
  // Alexa's constants: phi = sqrt(2), psi the root of psi^4 = psi + 4.
  constexpr double phi = 1.4142135623730951;
  constexpr double psi = 1.533751168755204288118041;
  std::vector<Eigen::Matrix3d> out;
  out.reserve(static_cast<std::size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) {
    const double s = i + 0.5;
    const double r = std::sqrt(s / n);
    const double R = std::sqrt(1.0 - s / n);
    const double alpha = 2.0 * std::numbers::pi * s / phi;
    const double beta = 2.0 * std::numbers::pi * s / psi;
    const Eigen::Quaterniond q(R * std::cos(beta), r * std::sin(alpha), r * std::cos(alpha), R * std::sin(beta));
    out.push_back(q.normalized().toRotationMatrix());
  }
  return out;
}

std::vector<Eigen::Matrix3d> yaw_turns(const Eigen::Matrix3d& R_ref, double step_deg) {
  std::vector<Eigen::Matrix3d> out;
  for (double a = 0.0; a < 360.0 - 1e-9; a += step_deg)
    out.push_back(Eigen::AngleAxisd(a * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_ref);
  return out;
}

}  // namespace cbostm::pose_detail
