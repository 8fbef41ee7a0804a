#include <cbostm/synth/reference_models.hpp>

#include <cbostm/error.hpp>
#include <cbostm/synth/objects.hpp>

#include "transforms.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cbostm::synth {
namespace {

constexpr double kPi = std::numbers::pi;
const Eigen::Vector3d kCartonSize{0.40, 0.30, 0.25};  // as world.cpp renders the box

int steps(double length, double spacing) { return std::max(1, static_cast<int>(std::lround(length / spacing))); }

// Cell centres, so that neighbouring faces do not put two points on a shared edge.
double cell(double half, int i, int n) { return -half + (i + 0.5) * 2.0 * half / n; }

void sample_box(const Eigen::Vector3d& h, double spacing, const Eigen::Isometry3d& T, std::vector<Eigen::Vector3f>& out) {
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = steps(2 * h[u], spacing), nv = steps(2 * h[v], spacing);
    for (double side : {-1.0, 1.0})
      for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
          Eigen::Vector3d p;
          p[axis] = side * h[axis];
          p[u] = cell(h[u], i, nu);
          p[v] = cell(h[v], j, nv);
          out.push_back((T * p).cast<float>());
        }
  }
}

void sample_cylinder(double r, double half_height, double spacing, const Eigen::Isometry3d& T,
                     std::vector<Eigen::Vector3f>& out) {
  const int na = steps(2 * kPi * r, spacing), nz = steps(2 * half_height, spacing);
  for (int i = 0; i < na; ++i) {
    const double a = 2 * kPi * (i + 0.5) / na;
    for (int j = 0; j < nz; ++j)
      out.push_back((T * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), cell(half_height, j, nz))).cast<float>());
  }
  const int nr = steps(r, spacing);
  for (double side : {-1.0, 1.0})
    for (int k = 0; k < nr; ++k) {
      const double rr = r * (k + 0.5) / nr;
      const int ring = steps(2 * kPi * rr, spacing);
      for (int i = 0; i < ring; ++i) {
        const double a = 2 * kPi * (i + 0.5) / ring;
        out.push_back((T * Eigen::Vector3d(rr * std::cos(a), rr * std::sin(a), side * half_height)).cast<float>());
      }
    }
}

void sample_sphere(double r, double spacing, const Eigen::Isometry3d& T, std::vector<Eigen::Vector3f>& out) {
  const int n = std::max(8, static_cast<int>(std::lround(4 * kPi * r * r / (spacing * spacing))));
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double s = std::sqrt(1.0 - z * z);
    out.push_back((T * Eigen::Vector3d(r * s * std::cos(golden * i), r * s * std::sin(golden * i), r * z)).cast<float>());
  }
}

DoorGeometry door_geometry(const ObjectSetup& o) { return DoorGeometry{.hinge_left = o.hinge_left}; }

}  // namespace

std::vector<Eigen::Vector3f> sample_surface(const Scene& scene, double spacing, const Eigen::Isometry3d& O_T_W) {
  if (!(spacing > 0.0)) throw Error(fmt::format("sample_surface: spacing {} must be > 0", spacing));
  std::vector<Eigen::Vector3f> out;
  for (const Primitive& p : scene.primitives()) {
    const Eigen::Isometry3d T = O_T_W * p.W_T_P;
    switch (p.shape) {
      case Shape::box: sample_box(p.half, spacing, T, out); break;
      case Shape::cylinder: sample_cylinder(p.half.x(), p.half.z(), spacing, T, out); break;
      case Shape::sphere: sample_sphere(p.half.x(), spacing, T, out); break;
    }
  }
  return out;
}

std::optional<ReferenceModel> reference_model(const ObjectSetup& object, double spacing) {
  ReferenceModel m;
  switch (object.model) {
    case Model::door: {
      const DoorGeometry g = door_geometry(object);
      m.W_T_O = door_leaf_pose(object.W_T_F, 0.0, g);
      Scene door;
      add_door(door, object.W_T_F, 0.0, g);
      // add_door also builds the frame and architrave, which stay put when the door opens: keep the
      // primitives whose centre lies in the leaf's slab of O (x from the hinge towards the latch,
      // below the head, within 13 cm of the leaf's faces: the handles reach 6.6 cm out).
      const Eigen::Isometry3d O_T_W = m.W_T_O.inverse();
      const double side = g.hinge_left ? 1.0 : -1.0;
      const double leaf = g.width - 0.10;
      Scene leaf_only;
      for (const Primitive& p : door.primitives()) {
        const Eigen::Vector3d c = O_T_W * p.W_T_P.translation();
        const double along = side * c.x();
        if (along > 0.0 && along < leaf && c.z() < g.height - 0.05 && std::abs(c.y()) < 0.13) {
          if (p.shape == Shape::box)
            leaf_only.add_box(p.W_T_P, 2.0 * p.half, p.material);
          else if (p.shape == Shape::cylinder)
            leaf_only.add_cylinder(p.W_T_P, p.half.x(), 2.0 * p.half.z(), p.material);
          else
            leaf_only.add_sphere(p.W_T_P.translation(), p.half.x(), p.material);
        }
      }
      m.points = sample_surface(leaf_only, spacing, O_T_W);
      return m;
    }
    case Model::box: {
      m.W_T_O = object.W_T_F * at(0.0, 0.0, kCartonSize.z() / 2);
      Scene s;
      add_carton(s, Eigen::Isometry3d::Identity(), kCartonSize);
      m.points = sample_surface(s, spacing);
      return m;
    }
    case Model::chair: {
      m.W_T_O = object.W_T_F;
      Scene s;
      add_chair(s, Eigen::Isometry3d::Identity());
      m.points = sample_surface(s, spacing);
      return m;
    }
    case Model::window:
    case Model::extinguisher: return std::nullopt;
  }
  return std::nullopt;
}

std::optional<Hinge> object_hinge(const ObjectSetup& object) {
  if (object.model != Model::door) return std::nullopt;
  // door_leaf_pose turns the leaf by Rz(+angle) for a left hinge and Rz(-angle) for a right one,
  // about the z axis of O: so opening is positive about +z (left) or -z (right) of the wall frame.
  const DoorGeometry g = door_geometry(object);
  const Eigen::Isometry3d W_T_O = door_leaf_pose(object.W_T_F, 0.0, g);
  Hinge h;
  h.point = W_T_O.translation();
  h.axis = (g.hinge_left ? 1.0 : -1.0) * W_T_O.linear().col(2);
  return h;
}

}  // namespace cbostm::synth
