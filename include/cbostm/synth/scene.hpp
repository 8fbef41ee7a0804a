#pragma once
// A scene of simple solids (boxes, cylinders, spheres) in the world frame W, and a ray caster.
// A few hundred primitives at most, so no BVH: each one carries a bounding sphere for an early out.
#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <vector>

namespace cbostm::synth {

struct Material {
  double albedo = 0.7;  // reflectance at the sensor's infrared wavelength, 0..1
  bool glass = false;   // stops the ray and returns nothing (the pattern is not seen on glass)
};

// Some surfaces, in IR reflectance.
namespace materials {
inline constexpr Material wall{0.75, false};
inline constexpr Material floor{0.40, false};
inline constexpr Material wood{0.50, false};
inline constexpr Material metal{0.45, false};
inline constexpr Material paint_red{0.55, false};  // red pigments reflect near infrared well
inline constexpr Material cardboard{0.60, false};
inline constexpr Material black_plastic{0.06, false};
inline constexpr Material fabric_dark{0.15, false};
inline constexpr Material glass{0.0, true};
}  // namespace materials

enum class Shape : std::uint8_t { box, cylinder, sphere };

struct Primitive {
  Shape shape = Shape::box;
  // Centre and axes: p_W = W_T_P * p_P. A cylinder's axis is its local z.
  Eigen::Isometry3d W_T_P = Eigen::Isometry3d::Identity();
  // Box: half edge lengths; cylinder: (radius, radius, half height); sphere: (radius, radius, radius).
  Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5);
  Material material;
  // Pixels of one surface count as one region when the sensor decides what is too thin to see;
  // the pieces of a wall around an opening share one.
  int surface = 0;
};

struct RayHit {
  double t = 0.0;                                // distance along the unit direction [m]
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, world frame, facing the ray
  int primitive = -1;                            // index into Scene::primitives
};

class Scene {
 public:
  // Each returns the surface id used (a new one unless `surface` >= 0 is given).
  int add_box(const Eigen::Isometry3d& W_T_P, const Eigen::Vector3d& size, Material m, int surface = -1);
  // Axis-aligned box between two corners, the quickest way to write walls and furniture.
  int add_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Material m, int surface = -1);
  int add_cylinder(const Eigen::Isometry3d& W_T_P, double radius, double height, Material m, int surface = -1);
  int add_sphere(const Eigen::Vector3d& center, double radius, Material m, int surface = -1);
  [[nodiscard]] int new_surface() { return next_surface_++; }
  // Adds all primitives of `other`, moved by W_T_other, with fresh surface ids.
  void append(const Scene& other, const Eigen::Isometry3d& W_T_other = Eigen::Isometry3d::Identity());

  [[nodiscard]] const std::vector<Primitive>& primitives() const { return primitives_; }
  [[nodiscard]] std::size_t size() const { return primitives_.size(); }

 private:
  int surface_for(int surface);
  std::vector<Primitive> primitives_;
  int next_surface_ = 0;
};

// Nearest hit of the ray origin + t * unit_dir with 0 < t < t_max, if any. Rays starting inside a
// solid do not hit it.
[[nodiscard]] std::optional<RayHit> cast_ray(const Scene& scene, const Eigen::Vector3d& origin,
                                             const Eigen::Vector3d& unit_dir, double t_max = 1e9);
// Hit of one primitive (same conventions), for the renderer and tests.
[[nodiscard]] std::optional<RayHit> intersect(const Primitive& p, const Eigen::Vector3d& origin,
                                              const Eigen::Vector3d& unit_dir, double t_max);
// Centre and radius of a sphere around the primitive.
[[nodiscard]] std::pair<Eigen::Vector3d, double> bounding_sphere(const Primitive& p);

}  // namespace cbostm::synth
