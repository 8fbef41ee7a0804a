#include <cbostm/synth/occlusion.hpp>

#include "transforms.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/synth/objects.hpp>
#include <cbostm/synth/render.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cbostm::synth {
namespace {

double primitive_support(const Primitive& p, const Eigen::Vector3d& n) {
  const Eigen::Matrix3d R = p.W_T_P.linear();
  const double c = n.dot(p.W_T_P.translation());
  switch (p.shape) {
    case Shape::box: return c + (R.transpose() * n).cwiseAbs().dot(p.half);
    case Shape::cylinder: {
      const double a = std::abs(n.dot(R.col(2)));
      return c + a * p.half.z() + p.half.x() * std::sqrt(std::max(0.0, 1.0 - a * a));
    }
    case Shape::sphere: return c + p.half.x();
  }
  return c;
}

struct Bounds {
  Eigen::Vector3d lo, hi;
};

Bounds bounds(const Primitive& p) {
  Bounds b;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i);
    b.hi[i] = primitive_support(p, e);
    b.lo[i] = -primitive_support(p, -e);
  }
  return b;
}

// Whether the occluder stands in a piece of the building (a bench, a radiator) by more than 1 cm
// along every axis; touching the floor or a wall is fine.
bool stands_in(const Scene& occluder, const Scene& building) {
  Bounds o{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
           Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (const Primitive& p : occluder.primitives()) {
    const Bounds b = bounds(p);
    o.lo = o.lo.cwiseMin(b.lo);
    o.hi = o.hi.cwiseMax(b.hi);
  }
  for (const Primitive& p : building.primitives()) {
    const Bounds b = bounds(p);
    if (((o.hi.cwiseMin(b.hi) - o.lo.cwiseMax(b.lo)).array() > 0.01).all()) return true;
  }
  return false;
}

}  // namespace

const char* to_string(OccluderPlacement p) {
  switch (p) {
    case OccluderPlacement::in_area: return "in-area";
    case OccluderPlacement::line_of_sight: return "line-of-sight";
  }
  return "?";
}

OccluderPlacement occluder_placement_from_string(const std::string& name) {
  for (OccluderPlacement p : {OccluderPlacement::in_area, OccluderPlacement::line_of_sight})
    if (name == to_string(p)) return p;
  throw Error(fmt::format("occluders '{}': expected in-area or line-of-sight", name));
}

void OccluderOptions::validate() const {
  if (!(min_distance >= 0.0 && min_distance <= max_distance && max_distance <= kMaxOccluderDistance))
    throw Error(fmt::format("occluder distance {},{}: expected 0 <= MIN <= MAX <= {} m from the wall", min_distance,
                            max_distance, kMaxOccluderDistance));
  if (!(min_hidden_share >= 0.0 && min_hidden_share <= 1.0))
    throw Error(fmt::format("occluder min_hidden_share {}: expected 0..1", min_hidden_share));
  if (attempts < 1) throw Error(fmt::format("occluder attempts {}: expected at least 1", attempts));
}

std::vector<AreaRay> area_rays(const Scene& scene, const AreaBox& area, const Eigen::Isometry3d& W_T_S,
                               const SensorModel& sensor) {
  const std::vector<float> depth = render_exact_depth(scene, W_T_S, sensor);
  const Eigen::Isometry3d A_T_W = area.W_T_A().inverse();
  const Eigen::Vector3d half = area.size / 2.0;
  std::vector<AreaRay> rays;
  for (int v = 0; v < sensor.height; ++v) {
    for (int u = 0; u < sensor.width; ++u) {
      const float z = depth[static_cast<std::size_t>(v) * static_cast<std::size_t>(sensor.width) + u];
      if (std::isnan(z)) continue;
      const Eigen::Vector3d ray_S((u - sensor.cx()) / sensor.fx(), (v - sensor.cy()) / sensor.fy(), 1.0);
      const Eigen::Vector3d p_A = A_T_W * (W_T_S * (ray_S * z));
      if ((p_A.cwiseAbs().array() > half.array()).any()) continue;
      rays.push_back({W_T_S.translation(), (W_T_S.linear() * ray_S).normalized(), z * ray_S.norm()});
    }
  }
  return rays;
}

double hidden_share(const std::vector<AreaRay>& rays, const Scene& occluder) {
  if (rays.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::size_t hidden = 0;
  for (const AreaRay& r : rays) {
    // A hit short of the area's surface by more than float rounding of the depth.
    const double t_max = r.t - 1e-4;
    for (const Primitive& p : occluder.primitives()) {
      if (intersect(p, r.origin, r.direction, t_max)) {
        ++hidden;
        break;
      }
    }
  }
  return static_cast<double>(hidden) / static_cast<double>(rays.size());
}

double support(const Scene& scene, const Eigen::Vector3d& n) {
  double s = -std::numeric_limits<double>::infinity();
  for (const Primitive& p : scene.primitives()) s = std::max(s, primitive_support(p, n));
  return s;
}

Scene occluder_shape(const std::string& kind, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto between = [&](double a, double b) { return a + (b - a) * uniform(rng); };
  // The same kinds and sizes as the in-area occluders (world.cpp), one draw a statement so that
  // the order of draws is fixed.
  Scene s;
  if (kind == "box") {
    const double width = between(0.45, 0.6);
    const double depth = between(0.35, 0.5);
    const double height = between(1.25, 1.55);
    const double yaw = between(-10.0, 10.0);
    add_carton(s, at(0.0, 0.0, height / 2) * rz_deg(yaw), {width, depth, height});
  } else if (kind == "bin") {
    const double r = between(0.26, 0.32);
    const double height = between(1.2, 1.4);
    const double albedo = between(0.05, 0.6);
    add_bin(s, Eigen::Isometry3d::Identity(), r, height, Material{albedo, false});
  } else if (kind == "chair") {
    const double yaw = between(-25.0, 25.0);
    const double back_top = between(1.2, 1.35);
    add_chair(s, rz_deg(-90.0 + yaw), back_top);  // its back to the wall, facing the robot
  } else if (kind == "person") {
    const double yaw = between(-180.0, 180.0);
    const double height = between(1.6, 1.9);
    const double albedo = between(0.05, 0.7);
    add_person(s, rz_deg(yaw), height, Material{albedo, false});
  } else {
    throw Error(fmt::format("occluder '{}': expected box, bin, chair or person", kind));
  }
  return s;
}

PlacedOccluder place_on_line_of_sight(const Scene& scene, const Scene& building, const Scene& shape,
                                      const Eigen::Isometry3d& W_T_F, const AreaBox& area,
                                      const Eigen::Isometry3d& W_T_S, const SensorModel& sensor,
                                      const OccluderOptions& options, std::mt19937_64& rng) {
  options.validate();
  const std::vector<AreaRay> rays = area_rays(scene, area, W_T_S, sensor);
  const Eigen::Isometry3d F_T_W = W_T_F.inverse();
  const Eigen::Vector3d eye = F_T_W * W_T_S.translation();
  const Eigen::Vector3d centre = F_T_W * area.center;
  // The area's and the occluder's extents along the wall (x of F) and across it (y of F; L has F's axes).
  const Eigen::Vector3d x_A = area.W_T_A().linear().transpose() * W_T_F.linear().col(0);
  const double area_half = x_A.cwiseAbs().dot(area.size / 2.0);
  const double right = support(shape, Eigen::Vector3d::UnitX());
  const double left = support(shape, -Eigen::Vector3d::UnitX());
  const double half_width = (right + left) / 2.0;
  const double middle = (right - left) / 2.0;
  const double toward_wall = support(shape, Eigen::Vector3d::UnitY());
  const double depth = toward_wall + support(shape, -Eigen::Vector3d::UnitY());

  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  PlacedOccluder best;
  bool best_clear = false;
  bool have_best = false;
  for (int attempt = 1; attempt <= options.attempts; ++attempt) {
    const double d = options.min_distance + (options.max_distance - options.min_distance) * uniform(rng);
    // Lateral offset: the occluder's middle anywhere from one edge of the area's view cone to the
    // other, widened by its own half width, at its depth (k = 0 at the eye, 1 at the area's centre).
    const double y_mid = -(d + depth / 2.0);
    const double k = (y_mid - eye.y()) / (centre.y() - eye.y());
    const double x_sight = eye.x() + k * (centre.x() - eye.x());
    const double x = x_sight + (area_half * k + half_width) * (2.0 * uniform(rng) - 1.0) - middle;
    PlacedOccluder p;
    p.scene.append(shape, W_T_F * at(x, -d - toward_wall, 0.0));
    p.distance = d;
    p.hidden_share = hidden_share(rays, p.scene);
    p.attempts = attempt;
    const bool clear = !stands_in(p.scene, building);
    if (clear && p.hidden_share >= options.min_hidden_share) return p;
    // Otherwise keep the best so far: clear of furniture first, then hiding the most.
    if (!have_best || (clear && !best_clear) || (clear == best_clear && p.hidden_share > best.hidden_share)) {
      best = std::move(p);
      best_clear = clear;
      have_best = true;
    }
  }
  best.attempts = options.attempts;
  return best;
}

}  // namespace cbostm::synth
