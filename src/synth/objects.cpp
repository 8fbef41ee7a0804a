#include <cbostm/synth/objects.hpp>

#include "transforms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cbostm::synth {
namespace {

// An axis-aligned box of the local frame L (corners lo, hi), placed by W_T_L.
int box_in(Scene& s, const Eigen::Isometry3d& W_T_L, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Material m,
           int surface = -1) {
  return s.add_box(W_T_L * at((lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2, (lo.z() + hi.z()) / 2), (hi - lo).cwiseAbs(),
                   m, surface);
}

// A cylinder of radius r between two points of the local frame L.
int rod_in(Scene& s, const Eigen::Isometry3d& W_T_L, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r,
           Material m, int surface = -1) {
  const Eigen::Vector3d axis = b - a;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()).toRotationMatrix();
  T.translation() = (a + b) / 2.0;
  return s.add_cylinder(W_T_L * T, r, axis.norm(), m, surface);
}

constexpr Material kFrame{0.70, false};   // white PVC or painted wood
constexpr Material kHandle{0.30, false};  // brushed steel: much of the pattern is reflected away
constexpr Material kRubber{0.05, false};

}  // namespace

void add_wall(Scene& scene, const Eigen::Isometry3d& W_T_F, double length, double height, double thickness,
              const std::vector<Opening>& openings, Material m) {
  std::vector<Opening> sorted = openings;
  std::sort(sorted.begin(), sorted.end(), [](const Opening& a, const Opening& b) { return a.x0 < b.x0; });
  const int surface = scene.new_surface();
  auto piece = [&](double x0, double x1, double z0, double z1) {
    if (x1 - x0 > 1e-6 && z1 - z0 > 1e-6)
      box_in(scene, W_T_F, {x0, 0.0, z0}, {x1, thickness, z1}, m, surface);
  };
  double cursor = 0.0;
  for (const Opening& o : sorted) {
    piece(cursor, o.x0, 0.0, height);
    piece(o.x0, o.x1, o.z1, height);
    piece(o.x0, o.x1, 0.0, o.z0);
    cursor = o.x1;
  }
  piece(cursor, length, 0.0, height);
}

Opening door_opening(const DoorGeometry& g) { return {-g.width / 2, g.width / 2, 0.0, g.height}; }

Eigen::Isometry3d door_leaf_pose(const Eigen::Isometry3d& W_T_F, double opening_deg, const DoorGeometry& g) {
  const double side = g.hinge_left ? 1.0 : -1.0;
  // Hinge on the inner face of the jamb, on the room side of the leaf.
  return W_T_F * at(-side * (g.width / 2 - 0.05), g.wall_thickness + 0.01, 0.0) * rz_deg(side * opening_deg);
}

void add_door(Scene& scene, const Eigen::Isometry3d& W_T_F, double opening_deg, const DoorGeometry& g) {
  const double w = g.width / 2;
  const double h = g.height;
  const double T = g.wall_thickness;
  // Frame: jambs and head inside the opening, a little proud of both wall faces.
  const int frame = scene.new_surface();
  box_in(scene, W_T_F, {-w, -0.01, 0.0}, {-w + 0.05, T + 0.01, h}, kFrame, frame);
  box_in(scene, W_T_F, {w - 0.05, -0.01, 0.0}, {w, T + 0.01, h}, kFrame, frame);
  box_in(scene, W_T_F, {-w, -0.01, h - 0.05}, {w, T + 0.01, h}, kFrame, frame);
  // Architrave on the corridor face.
  const int trim = scene.new_surface();
  box_in(scene, W_T_F, {-w - 0.07, -0.015, 0.0}, {-w, 0.0, h + 0.07}, kFrame, trim);
  box_in(scene, W_T_F, {w, -0.015, 0.0}, {w + 0.07, 0.0, h + 0.07}, kFrame, trim);
  box_in(scene, W_T_F, {-w, -0.015, h}, {w, 0.0, h + 0.07}, kFrame, trim);

  // Leaf, in its hinge frame O: x from the hinge towards the latch (mirrored for a right hinge).
  const double side = g.hinge_left ? 1.0 : -1.0;
  const double leaf = g.width - 0.10;
  const Eigen::Isometry3d W_T_O = door_leaf_pose(W_T_F, opening_deg, g);
  box_in(scene, W_T_O, {0.0, -0.04, 0.01}, {side * leaf, 0.0, h - 0.06}, materials::wood);
  // Lever handles on both faces, 7 cm from the latch edge, pointing towards the hinge.
  const double xh = side * (leaf - 0.07);
  for (double face : {-1.0, 1.0}) {
    const double y0 = face < 0 ? -0.04 : 0.0;  // the face the handle sits on
    const int handle = scene.new_surface();
    rod_in(scene, W_T_O, {xh, y0, 1.0}, {xh, y0 + face * 0.012, 1.0}, 0.026, kHandle, handle);
    box_in(scene, W_T_O, {xh - 0.011, y0 + face * 0.012, 0.989}, {xh + 0.011, y0 + face * 0.06, 1.011}, kHandle, handle);
    box_in(scene, W_T_O, {xh, y0 + face * 0.045, 0.99}, {xh - side * 0.13, y0 + face * 0.066, 1.01}, kHandle, handle);
  }
}

Opening window_opening(const WindowGeometry& g) { return {-g.width / 2, g.width / 2, g.sill, g.sill + g.height}; }

void add_window(Scene& scene, const Eigen::Isometry3d& W_T_F, const Sash& left, const Sash& right,
                const WindowGeometry& g) {
  const double w = g.width / 2;
  const double z0 = g.sill;
  const double z1 = g.sill + g.height;
  const double p = 0.06;  // frame profile width
  // Fixed frame, at the corridor face of the wall.
  const int frame = scene.new_surface();
  box_in(scene, W_T_F, {-w, 0.0, z0}, {-w + p, 0.07, z1}, kFrame, frame);
  box_in(scene, W_T_F, {w - p, 0.0, z0}, {w, 0.07, z1}, kFrame, frame);
  box_in(scene, W_T_F, {-w, 0.0, z0}, {w, 0.07, z0 + p}, kFrame, frame);
  box_in(scene, W_T_F, {-w, 0.0, z1 - p}, {w, 0.07, z1}, kFrame, frame);
  // Interior sill board below the opening.
  box_in(scene, W_T_F, {-w - 0.08, -0.07, z0 - 0.03}, {w + 0.08, 0.0, z0}, kFrame);

  // Sashes fill the frame's inner opening, hinged at its outer corners on the corridor face.
  const double sw = w - p;  // sash width
  const double sz0 = z0 + p;
  const double sz1 = z1 - p;
  for (int k = 0; k < 2; ++k) {
    const Sash& sash = k == 0 ? left : right;
    const double side = k == 0 ? 1.0 : -1.0;  // local x runs from the hinge towards the middle
    const double angle = sash.open ? sash.angle_deg : 0.0;
    const Eigen::Isometry3d W_T_H = W_T_F * at(-side * sw, 0.0, 0.0) * rz_deg(-side * angle);
    const int s = scene.new_surface();
    box_in(scene, W_T_H, {0.0, 0.0, sz0}, {side * p, 0.06, sz1}, kFrame, s);
    box_in(scene, W_T_H, {side * (sw - p), 0.0, sz0}, {side * sw, 0.06, sz1}, kFrame, s);
    box_in(scene, W_T_H, {0.0, 0.0, sz0}, {side * sw, 0.06, sz0 + p}, kFrame, s);
    box_in(scene, W_T_H, {0.0, 0.0, sz1 - p}, {side * sw, 0.06, sz1}, kFrame, s);
    box_in(scene, W_T_H, {side * p, 0.025, sz0 + p}, {side * (sw - p), 0.035, sz1 - p}, materials::glass);
    if (k == 1) {  // the handle sits on the right sash's meeting stile
      const double zc = (sz0 + sz1) / 2;
      const int handle = scene.new_surface();
      box_in(scene, W_T_H, {-(sw - 0.045), -0.02, zc - 0.03}, {-(sw - 0.015), 0.0, zc + 0.03}, kHandle, handle);
      box_in(scene, W_T_H, {-(sw - 0.04), -0.045, zc - 0.12}, {-(sw - 0.02), -0.02, zc + 0.01}, kHandle, handle);
    }
  }
}

void add_extinguisher(Scene& scene, const Eigen::Isometry3d& W_T_F, bool present) {
  // Bracket: a back plate with a hook for the neck.
  const int bracket = scene.new_surface();
  box_in(scene, W_T_F, {-0.04, -0.012, 0.95}, {0.04, 0.0, 1.40}, materials::metal, bracket);
  box_in(scene, W_T_F, {-0.03, -0.07, 1.33}, {0.03, -0.012, 1.36}, materials::metal, bracket);
  if (!present) return;
  const double y = -0.012 - 0.085;  // body axis, clear of the plate
  const int body = scene.new_surface();
  scene.add_cylinder(W_T_F * at(0.0, y, 1.05), 0.08, 0.50, materials::paint_red, body);
  scene.add_sphere(W_T_F * Eigen::Vector3d(0.0, y, 1.265), 0.078, materials::paint_red, body);
  rod_in(scene, W_T_F, {0.0, y, 1.33}, {0.0, y, 1.39}, 0.02, materials::metal);
  const int valve = scene.new_surface();
  box_in(scene, W_T_F, {-0.025, y - 0.02, 1.39}, {0.025, y + 0.02, 1.44}, materials::metal, valve);
  box_in(scene, W_T_F, {-0.02, y - 0.01, 1.44}, {0.11, y + 0.01, 1.455}, materials::metal, valve);
  // The hose hangs down the side: black rubber, 18 mm across, hardly ever seen by the camera.
  rod_in(scene, W_T_F, {0.03, y, 1.40}, {0.095, y - 0.03, 0.95}, 0.009, kRubber);
}

void add_carton(Scene& scene, const Eigen::Isometry3d& W_T_O, const Eigen::Vector3d& size, Material m) {
  scene.add_box(W_T_O, size, m);
}

void add_chair(Scene& scene, const Eigen::Isometry3d& W_T_O, double back_top, Material seat, Material legs) {
  box_in(scene, W_T_O, {-0.22, -0.22, 0.44}, {0.22, 0.22, 0.48}, seat);
  for (double sx : {-0.19, 0.19})
    for (double sy : {-0.19, 0.19}) rod_in(scene, W_T_O, {sx, sy, 0.0}, {sx, sy, 0.44}, 0.014, legs);
  for (double sy : {-0.19, 0.19}) rod_in(scene, W_T_O, {-0.19, sy, 0.48}, {-0.19, sy, back_top}, 0.014, legs);
  box_in(scene, W_T_O, {-0.215, -0.21, back_top - 0.26}, {-0.19, 0.21, back_top}, seat);
}

void add_person(Scene& scene, const Eigen::Isometry3d& W_T_O, double height, Material clothes) {
  const double s = height / 1.75;
  const Material trousers{std::clamp(clothes.albedo * 0.7, 0.03, 1.0), false};
  const Material skin{0.45, false};
  for (double sy : {-0.1, 0.1}) rod_in(scene, W_T_O, {0.0, sy, 0.0}, {0.0, sy, 0.86 * s}, 0.065, trousers);
  box_in(scene, W_T_O, {-0.11, -0.19, 0.84 * s}, {0.11, 0.19, 1.46 * s}, clothes);
  for (double sy : {-0.245, 0.245}) rod_in(scene, W_T_O, {0.0, sy, 0.80 * s}, {0.0, sy, 1.44 * s}, 0.045, clothes);
  rod_in(scene, W_T_O, {0.0, 0.0, 1.46 * s}, {0.0, 0.0, height - 0.2}, 0.05, skin);
  scene.add_sphere(W_T_O * Eigen::Vector3d(0.0, 0.0, height - 0.11), 0.105, skin);
}

void add_bin(Scene& scene, const Eigen::Isometry3d& W_T_O, double radius, double height, Material m) {
  const int s = scene.new_surface();
  scene.add_cylinder(W_T_O * at(0.0, 0.0, (height - 0.03) / 2), radius, height - 0.03, m, s);
  scene.add_cylinder(W_T_O * at(0.0, 0.0, height - 0.015), radius + 0.02, 0.03, m, s);
}

double lowest_z(const Scene& scene) {
  double lo = std::numeric_limits<double>::infinity();
  for (const Primitive& p : scene.primitives()) {
    const Eigen::Vector3d h = p.half;
    switch (p.shape) {
      case Shape::sphere: lo = std::min(lo, p.W_T_P.translation().z() - h.x()); break;
      case Shape::box:
        for (int c = 0; c < 8; ++c) {
          const Eigen::Vector3d corner((c & 1 ? 1 : -1) * h.x(), (c & 2 ? 1 : -1) * h.y(), (c & 4 ? 1 : -1) * h.z());
          lo = std::min(lo, (p.W_T_P * corner).z());
        }
        break;
      case Shape::cylinder:
        for (int k = 0; k < 16; ++k) {
          const double a = k * std::numbers::pi / 8;
          for (double z : {-h.z(), h.z()})
            lo = std::min(lo, (p.W_T_P * Eigen::Vector3d(h.x() * std::cos(a), h.x() * std::sin(a), z)).z());
        }
        break;
    }
  }
  return lo;
}

}  // namespace cbostm::synth
