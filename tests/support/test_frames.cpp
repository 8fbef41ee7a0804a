#include "test_frames.hpp"

#include <cmath>
#include <limits>

namespace cbostm::test {

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

namespace {
// Slab test; returns the entry distance along the ray or +inf.
double hit_box(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t0 = 0.0;
  double t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double inv = 1.0 / d[i];
    double a = (b.min[i] - o[i]) * inv;
    double c = (b.max[i] - o[i]) * inv;
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}
}  // namespace

Frame render_boxes(const std::vector<Box>& boxes, const Eigen::Isometry3d& W_T_S, const Camera& cam,
                   std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Frame f;
  f.width = static_cast<std::uint32_t>(cam.width);
  f.height = static_cast<std::uint32_t>(cam.height);
  f.W_T_S = W_T_S;
  f.points.resize(f.width * f.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Vector3d origin = W_T_S.translation();
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray_s((u - cam.width / 2.0 + 0.5) / cam.fx, (v - cam.height / 2.0 + 0.5) / cam.fy, 1.0);
      const Eigen::Vector3d dir_w = W_T_S.linear() * ray_s.normalized();
      double t = std::numeric_limits<double>::infinity();
      for (const Box& b : boxes) t = std::min(t, hit_box(b, origin, dir_w));
      Eigen::Vector3f& p = f.points[static_cast<std::size_t>(v) * f.width + u];
      const double z = t * ray_s.normalized().z();
      if (!std::isfinite(t) || z < cam.min_range || z > cam.max_range || uniform(rng) < cam.dropout) {
        p = Eigen::Vector3f(nan, nan, nan);
        continue;
      }
      const double z_noisy = z + gauss(rng) * cam.noise_at_1m * z * z;
      p = (ray_s * z_noisy).cast<float>();
    }
  }
  return f;
}

}  // namespace cbostm::test
