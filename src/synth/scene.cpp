#include <cbostm/synth/scene.hpp>

#include "intersect.hpp"

#include <cmath>
#include <limits>

namespace cbostm::synth {
namespace detail {
namespace {

bool box(const Eigen::Vector3d& h, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, double& t,
         Eigen::Vector3d& n) {
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (o[i] < -h[i] || o[i] > h[i]) return false;  // parallel to the slab and outside it
      continue;
    }
    const double inv = 1.0 / d[i];
    double t0 = (-h[i] - o[i]) * inv;
    double t1 = (h[i] - o[i]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_near) {
      t_near = t0;
      axis = i;
    }
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return false;
  }
  if (axis < 0 || t_near <= 0.0 || t_near >= t_max) return false;
  t = t_near;
  n = Eigen::Vector3d::Zero();
  n[axis] = d[axis] > 0.0 ? -1.0 : 1.0;
  return true;
}

bool cylinder(const Eigen::Vector3d& h, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, double& t,
              Eigen::Vector3d& n) {
  const double r = h.x();
  const double hz = h.z();
  double best = t_max;
  bool found = false;
  // Side: |(o + t d)_xy| = r.
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-12) {
    const double b = o.x() * d.x() + o.y() * d.y();
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double ts = (-b - std::sqrt(disc)) / a;
      if (ts > 0.0 && ts < best) {
        const double z = o.z() + ts * d.z();
        if (z >= -hz && z <= hz) {
          best = ts;
          n = Eigen::Vector3d(o.x() + ts * d.x(), o.y() + ts * d.y(), 0.0) / r;
          found = true;
        }
      }
    }
  }
  // Caps: z = +-hz.
  if (std::abs(d.z()) > 1e-12) {
    const double cap = d.z() > 0.0 ? -hz : hz;  // only the cap facing the ray can be entered
    const double tc = (cap - o.z()) / d.z();
    if (tc > 0.0 && tc < best) {
      const double x = o.x() + tc * d.x();
      const double y = o.y() + tc * d.y();
      if (x * x + y * y <= r * r) {
        best = tc;
        n = Eigen::Vector3d(0.0, 0.0, cap > 0.0 ? 1.0 : -1.0);
        found = true;
      }
    }
  }
  if (found) t = best;
  return found;
}

bool sphere(const Eigen::Vector3d& h, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, double& t,
            Eigen::Vector3d& n) {
  const double r = h.x();
  const double b = o.dot(d);
  const double c = o.squaredNorm() - r * r;
  if (c < 0.0) return false;  // inside
  const double disc = b * b - c;
  if (disc < 0.0) return false;
  const double ts = -b - std::sqrt(disc);
  if (ts <= 0.0 || ts >= t_max) return false;
  t = ts;
  n = (o + ts * d) / r;
  return true;
}

}  // namespace

bool intersect_local(Shape shape, const Eigen::Vector3d& half, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                     double t_max, double& t, Eigen::Vector3d& normal) {
  switch (shape) {
    case Shape::box: return box(half, o, d, t_max, t, normal);
    case Shape::cylinder: return cylinder(half, o, d, t_max, t, normal);
    case Shape::sphere: return sphere(half, o, d, t_max, t, normal);
  }
  return false;
}

}  // namespace detail

int Scene::surface_for(int surface) {
  if (surface < 0) return next_surface_++;
  if (surface >= next_surface_) next_surface_ = surface + 1;
  return surface;
}

int Scene::add_box(const Eigen::Isometry3d& W_T_P, const Eigen::Vector3d& size, Material m, int surface) {
  Primitive p;
  p.shape = Shape::box;
  p.W_T_P = W_T_P;
  p.half = size / 2.0;
  p.material = m;
  p.surface = surface_for(surface);
  primitives_.push_back(p);
  return p.surface;
}

int Scene::add_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Material m, int surface) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = (lo + hi) / 2.0;
  return add_box(T, (hi - lo).cwiseAbs(), m, surface);
}

int Scene::add_cylinder(const Eigen::Isometry3d& W_T_P, double radius, double height, Material m, int surface) {
  Primitive p;
  p.shape = Shape::cylinder;
  p.W_T_P = W_T_P;
  p.half = Eigen::Vector3d(radius, radius, height / 2.0);
  p.material = m;
  p.surface = surface_for(surface);
  primitives_.push_back(p);
  return p.surface;
}

int Scene::add_sphere(const Eigen::Vector3d& center, double radius, Material m, int surface) {
  Primitive p;
  p.shape = Shape::sphere;
  p.W_T_P = Eigen::Isometry3d::Identity();
  p.W_T_P.translation() = center;
  p.half = Eigen::Vector3d::Constant(radius);
  p.material = m;
  p.surface = surface_for(surface);
  primitives_.push_back(p);
  return p.surface;
}

void Scene::append(const Scene& other, const Eigen::Isometry3d& W_T_other) {
  const int offset = next_surface_;
  for (Primitive p : other.primitives_) {
    p.W_T_P = W_T_other * p.W_T_P;
    p.surface += offset;
    primitives_.push_back(p);
  }
  next_surface_ += other.next_surface_;
}

std::optional<RayHit> intersect(const Primitive& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir,
                                double t_max) {
  const Eigen::Matrix3d Rt = p.W_T_P.linear().transpose();
  const Eigen::Vector3d o = Rt * (origin - p.W_T_P.translation());
  const Eigen::Vector3d d = Rt * unit_dir;
  double t = 0.0;
  Eigen::Vector3d n;
  if (!detail::intersect_local(p.shape, p.half, o, d, t_max, t, n)) return std::nullopt;
  return RayHit{t, p.W_T_P.linear() * n, -1};
}

std::optional<RayHit> cast_ray(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir,
                               double t_max) {
  std::optional<RayHit> best;
  const auto& prims = scene.primitives();
  for (std::size_t i = 0; i < prims.size(); ++i) {
    auto hit = intersect(prims[i], origin, unit_dir, best ? best->t : t_max);
    if (hit) {
      hit->primitive = static_cast<int>(i);
      best = hit;
    }
  }
  return best;
}

std::pair<Eigen::Vector3d, double> bounding_sphere(const Primitive& p) {
  const double r = p.shape == Shape::cylinder ? std::hypot(p.half.x(), p.half.z()) : p.half.norm();
  return {p.W_T_P.translation(), p.shape == Shape::sphere ? p.half.x() : r};
}

}  // namespace cbostm::synth
