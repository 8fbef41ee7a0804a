#include "scene_sampling.hpp"

#include <cbostm/synth/objects.hpp>

#include <cmath>
#include <numbers>
#include <random>

namespace cbostm::test {
namespace {

void add(PoseReference& ref, const Eigen::Isometry3d& T, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  ref.points.push_back((T * p).cast<float>());
  ref.normals.push_back((T.linear() * n).cast<float>());
}

int steps(double length, double spacing) { return std::max(1, static_cast<int>(std::lround(length / spacing))); }

}  // namespace

PoseReference sample_scene(const synth::Scene& scene, double spacing, const Eigen::Isometry3d& O_T_W,
                           bool (*keep)(const Eigen::Vector3d&)) {
  PoseReference ref;
  ref.source = "synthetic model";
  ref.outward_normals = true;
  for (const synth::Primitive& prim : scene.primitives()) {
    const Eigen::Isometry3d T = O_T_W * prim.W_T_P;
    if (keep && !keep(T.translation())) continue;
    const Eigen::Vector3d h = prim.half;
    if (prim.shape == synth::Shape::box) {
      for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        const int nu = steps(2 * h[u], spacing), nv = steps(2 * h[v], spacing);
        for (double side : {-1.0, 1.0})
          for (int i = 0; i < nu; ++i)
            for (int j = 0; j < nv; ++j) {
              Eigen::Vector3d p, n = Eigen::Vector3d::Zero();
              p[axis] = side * h[axis];
              p[u] = -h[u] + (i + 0.5) * 2 * h[u] / nu;
              p[v] = -h[v] + (j + 0.5) * 2 * h[v] / nv;
              n[axis] = side;
              add(ref, T, p, n);
            }
      }
    } else if (prim.shape == synth::Shape::cylinder) {
      const double r = h.x();
      const int na = steps(2 * std::numbers::pi * r, spacing), nz = steps(2 * h.z(), spacing);
      for (int i = 0; i < na; ++i) {
        const double a = 2 * std::numbers::pi * (i + 0.5) / na;
        const Eigen::Vector3d n(std::cos(a), std::sin(a), 0.0);
        for (int j = 0; j < nz; ++j) add(ref, T, Eigen::Vector3d(r * n.x(), r * n.y(), -h.z() + (j + 0.5) * 2 * h.z() / nz), n);
      }
      const int nr = steps(r, spacing);
      for (double side : {-1.0, 1.0})
        for (int k = 0; k < nr; ++k) {
          const double rr = r * (k + 0.5) / nr;
          const int ring = steps(2 * std::numbers::pi * rr, spacing);
          for (int i = 0; i < ring; ++i) {
            const double a = 2 * std::numbers::pi * (i + 0.5) / ring;
            add(ref, T, Eigen::Vector3d(rr * std::cos(a), rr * std::sin(a), side * h.z()), Eigen::Vector3d(0, 0, side));
          }
        }
    }
  }
  return ref;
}

PoseReference chair_reference(double spacing) {
  synth::Scene scene;
  synth::add_chair(scene, Eigen::Isometry3d::Identity());
  PoseReference ref = sample_scene(scene, spacing);
  ref.source = "synth chair model";
  return ref;
}

PoseReference door_leaf_reference(bool hinge_left, double spacing) {
  synth::Scene scene;
  synth::DoorGeometry g;
  g.hinge_left = hinge_left;
  synth::add_door(scene, Eigen::Isometry3d::Identity(), 0.0, g);
  const Eigen::Isometry3d O_T_F = synth::door_leaf_pose(Eigen::Isometry3d::Identity(), 0.0, g).inverse();
  // The leaf spans |x| in [0, width - 0.1] of O below the head; the frame lies outside that.
  PoseReference ref = sample_scene(scene, spacing, O_T_F, hinge_left ? +[](const Eigen::Vector3d& c) {
    return c.x() > 0.0 && c.x() < 0.80 && c.z() < 2.05 && std::abs(c.y()) < 0.1;
  } : +[](const Eigen::Vector3d& c) { return c.x() < 0.0 && c.x() > -0.80 && c.z() < 2.05 && std::abs(c.y()) < 0.1; });
  ref.source = hinge_left ? "synth door leaf (left hinge)" : "synth door leaf (right hinge)";
  return ref;
}

HingedDoor hinged_door(const synth::ObjectSetup& door) {
  HingedDoor d;
  std::mt19937_64 closed_rng(1);
  d.closed = synth::sample_state(door, "closed", synth::Split::train, closed_rng);
  d.reference = door_leaf_reference(door.hinge_left);
  d.reference.W_T_O = *d.closed.W_T_O;
  d.hinge = Hinge{d.reference.W_T_O.translation(), door.W_T_F.linear() * Eigen::Vector3d(0, 0, door.hinge_left ? 1 : -1), {}};
  return d;
}

synth::ObjectState HingedDoor::opened(const synth::ObjectSetup& door, double angle_deg) const {
  synth::ObjectState st = closed;
  st.angle_deg = angle_deg;
  st.label = door.labels[static_cast<std::size_t>(std::lround(angle_deg / 22.5))];
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(angle_deg * std::numbers::pi / 180.0, hinge.axis).toRotationMatrix();
  turn.translation() = hinge.point - turn.linear() * hinge.point;
  st.W_T_O = turn * *closed.W_T_O;
  return st;
}

synth::SynthFrame render_state(const synth::World& world, const synth::ObjectSetup& object,
                               const synth::ObjectState& state, std::uint64_t seed,
                               const synth::SensorModel& sensor) {
  synth::FrameRequest req;
  req.object = object.id;
  req.label = state.label;
  req.seed = seed;
  req.robot = world.robots[seed % world.robots.size()].name;
  req.state = state;
  req.sensor = sensor;
  return synth::render_object_frame(world, req);
}

}  // namespace cbostm::test
