#include <cbostm/synth/reference_models.hpp>

#include <cbostm/core/error.hpp>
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

// Appends a point given in the primitive's frame, with its outward normal, both moved by T.
void put(SurfaceSamples& out, const Eigen::Isometry3d& T, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  out.points.push_back((T * p).cast<float>());
  out.normals.push_back((T.linear() * n).normalized().cast<float>());
}

void sample_box(const Eigen::Vector3d& h, double spacing, const Eigen::Isometry3d& T, SurfaceSamples& out) {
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
          Eigen::Vector3d n = Eigen::Vector3d::Zero();
          n[axis] = side;
          put(out, T, p, n);
        }
  }
}

void sample_cylinder(double r, double half_height, double spacing, const Eigen::Isometry3d& T,
                     SurfaceSamples& out) {
  const int na = steps(2 * kPi * r, spacing), nz = steps(2 * half_height, spacing);
  for (int i = 0; i < na; ++i) {
    const double a = 2 * kPi * (i + 0.5) / na;
    for (int j = 0; j < nz; ++j)
      put(out, T, Eigen::Vector3d(r * std::cos(a), r * std::sin(a), cell(half_height, j, nz)),
          Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
  }
  const int nr = steps(r, spacing);
  for (double side : {-1.0, 1.0})
    for (int k = 0; k < nr; ++k) {
      const double rr = r * (k + 0.5) / nr;
      const int ring = steps(2 * kPi * rr, spacing);
      for (int i = 0; i < ring; ++i) {
        const double a = 2 * kPi * (i + 0.5) / ring;
        put(out, T, Eigen::Vector3d(rr * std::cos(a), rr * std::sin(a), side * half_height),
            Eigen::Vector3d(0.0, 0.0, side));
      }
    }
}

void sample_sphere(double r, double spacing, const Eigen::Isometry3d& T, SurfaceSamples& out) {
  const int n = std::max(8, static_cast<int>(std::lround(4 * kPi * r * r / (spacing * spacing))));
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double s = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d u(s * std::cos(golden * i), s * std::sin(golden * i), z);
    put(out, T, r * u, u);
  }
}

// Whether a world point lies inside the primitive or within `tol` of its surface.
bool covered_by(const Primitive& p, const Eigen::Vector3d& x_W, double tol) {
  const Eigen::Vector3d x = p.W_T_P.inverse() * x_W;
  switch (p.shape) {
    case Shape::box: return (x.cwiseAbs() - p.half).maxCoeff() <= tol;
    case Shape::cylinder: return x.head<2>().norm() <= p.half.x() + tol && std::abs(x.z()) <= p.half.z() + tol;
    case Shape::sphere: return x.norm() <= p.half.x() + tol;
  }
  return false;
}

DoorGeometry door_geometry(const ObjectSetup& o) { return DoorGeometry{.hinge_left = o.hinge_left}; }

}  // namespace

SurfaceSamples sample_surface_with_normals(const Scene& scene, double spacing, const Eigen::Isometry3d& O_T_W) {
  if (!(spacing > 0.0)) throw Error(fmt::format("sample_surface: spacing {} must be > 0", spacing));
  // Samples on a face that touches or lies inside another primitive (a chair leg's top against
  // the seat, a handle's base on the leaf) are not on the object's surface: nothing can see them,
  // and their normals would point into the solid. 1 mm of contact counts; cell centres keep
  // samples of neighbouring coplanar faces at least spacing/2 from each other's edges.
  const double contact = std::min(0.001, spacing / 4);
  const Eigen::Isometry3d W_T_O = O_T_W.inverse();
  const std::vector<Primitive>& prims = scene.primitives();
  SurfaceSamples out;
  for (std::size_t k = 0; k < prims.size(); ++k) {
    const Primitive& p = prims[k];
    const Eigen::Isometry3d T = O_T_W * p.W_T_P;
    SurfaceSamples one;
    switch (p.shape) {
      case Shape::box: sample_box(p.half, spacing, T, one); break;
      case Shape::cylinder: sample_cylinder(p.half.x(), p.half.z(), spacing, T, one); break;
      case Shape::sphere: sample_sphere(p.half.x(), spacing, T, one); break;
    }
    for (std::size_t i = 0; i < one.points.size(); ++i) {
      const Eigen::Vector3d x_W = W_T_O * one.points[i].cast<double>();
      bool hidden = false;
      for (std::size_t o = 0; o < prims.size() && !hidden; ++o) hidden = o != k && covered_by(prims[o], x_W, contact);
      if (hidden) continue;
      out.points.push_back(one.points[i]);
      out.normals.push_back(one.normals[i]);
    }
  }
  return out;
}

std::vector<Eigen::Vector3f> sample_surface(const Scene& scene, double spacing, const Eigen::Isometry3d& O_T_W) {
  return sample_surface_with_normals(scene, spacing, O_T_W).points;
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
      SurfaceSamples leaf_surface = sample_surface_with_normals(leaf_only, spacing, O_T_W);
      m.points = std::move(leaf_surface.points);
      m.normals = std::move(leaf_surface.normals);
      return m;
    }
    case Model::box: {
      m.W_T_O = object.W_T_F * at(0.0, 0.0, kCartonSize.z() / 2);
      Scene s;
      add_carton(s, Eigen::Isometry3d::Identity(), kCartonSize);
      SurfaceSamples surface = sample_surface_with_normals(s, spacing);
      m.points = std::move(surface.points);
      m.normals = std::move(surface.normals);
      return m;
    }
    case Model::chair: {
      m.W_T_O = object.W_T_F;
      Scene s;
      add_chair(s, Eigen::Isometry3d::Identity());
      SurfaceSamples surface = sample_surface_with_normals(s, spacing);
      m.points = std::move(surface.points);
      m.normals = std::move(surface.normals);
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
