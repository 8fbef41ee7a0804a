#include <cbostm/synth/world.hpp>

#include "transforms.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/synth/render.hpp>

#include "seed.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cbostm::synth {
namespace {

Eigen::Isometry3d north_wall(double x) { return at(x, 4.0, 0.0); }
Eigen::Isometry3d south_wall(double x) { return at(x, 0.0, 0.0) * rz_deg(180.0); }

constexpr double kWallHeight = 2.7;
constexpr double kWallThickness = 0.15;

const std::vector<std::string> kDoorLabels = {"closed", "open_22.5", "open_45", "open_67.5", "open_90"};

DoorGeometry door_geometry(const ObjectSetup& o) {
  DoorGeometry g;
  g.wall_thickness = kWallThickness;
  g.hinge_left = o.hinge_left;
  return g;
}

// A planned stop at (x, y) of frame F, facing the point (tx, ty) of F.
Eigen::Isometry3d stop_facing(const Eigen::Isometry3d& W_T_F, double x, double y, double tx, double ty) {
  return W_T_F * at(x, y, 0.0) * rz_deg(std::atan2(ty - y, tx - x) * 180.0 / std::numbers::pi);
}

AreaBox area_in(const Eigen::Isometry3d& W_T_F, const Eigen::Vector3d& center_F, const Eigen::Vector3d& size) {
  AreaBox a;
  a.center = W_T_F * center_F;
  a.size = size;
  a.rpy_deg = rpy_deg_from_rotation(W_T_F.linear());
  for (int i = 0; i < 3; ++i)
    if (std::abs(a.rpy_deg[i]) < 1e-9) a.rpy_deg[i] = 0.0;
  return a;
}

ObjectSetup door_object(const std::string& id, const Eigen::Isometry3d& W_T_F, bool hinge_left) {
  ObjectSetup o;
  o.id = id;
  o.model = Model::door;
  o.W_T_F = W_T_F;
  o.hinge_left = hinge_left;
  const double side = hinge_left ? 1.0 : -1.0;
  // Holds the frame, the architrave and the leaf swept from 0 to 90 deg into the room. The wall
  // face (y = 0) and the closed leaf lie mid-cell, not on a cell boundary where noise flips bits.
  o.area = area_in(W_T_F, {side * 0.03, 0.325, 1.125}, {1.3, 1.35, 2.15});
  o.grid = {7, 5, 10};
  o.labels = kDoorLabels;
  // From the side away from the hinge, so that a leaf opened 90 deg still shows its face.
  o.stop = stop_facing(W_T_F, side * 0.7, -2.7, 0.0, 0.3);
  return o;
}

void add_building(Scene& b) {
  using materials::floor;
  using materials::wall;
  // Floors and ceilings only where there is a building: through an open window there is nothing.
  auto slab = [&](double x0, double y0, double x1, double y1) {
    b.add_box(Eigen::Vector3d(x0, y0, -0.1), Eigen::Vector3d(x1, y1, 0.0), floor);
    b.add_box(Eigen::Vector3d(x0, y0, kWallHeight), Eigen::Vector3d(x1, y1, kWallHeight + 0.1), wall);
  };
  slab(-1.15, -0.15, 20.15, 4.15);  // hall
  slab(0.05, 4.15, 4.35, 7.65);     // room 101, behind door_101
  slab(3.0, -3.65, 7.0, -0.15);     // room 102, behind door_102

  // Hall walls, the long ones with the openings of the door, the window and door_102.
  const Opening d = door_opening();
  const Opening w = window_opening();
  add_wall(b, at(-1.15, 4.0, 0.0), 21.3, kWallHeight, kWallThickness,
           {{d.x0 + 3.15, d.x1 + 3.15, d.z0, d.z1}, {w.x0 + 8.65, w.x1 + 8.65, w.z0, w.z1}});
  add_wall(b, at(20.15, 0.0, 0.0) * rz_deg(180.0), 21.3, kWallHeight, kWallThickness,
           {{d.x0 + 15.15, d.x1 + 15.15, d.z0, d.z1}});
  b.add_box(Eigen::Vector3d(-1.3, -0.15, 0.0), Eigen::Vector3d(-1.15, 4.15, kWallHeight), wall);
  b.add_box(Eigen::Vector3d(20.15, -0.15, 0.0), Eigen::Vector3d(20.3, 4.15, kWallHeight), wall);

  // Room 101: walls, a desk, a cabinet and a chair.
  const int r101 = b.new_surface();
  b.add_box(Eigen::Vector3d(0.05, 4.15, 0.0), Eigen::Vector3d(0.2, 7.5, kWallHeight), wall, r101);
  b.add_box(Eigen::Vector3d(4.2, 4.15, 0.0), Eigen::Vector3d(4.35, 7.5, kWallHeight), wall, r101);
  b.add_box(Eigen::Vector3d(0.05, 7.5, 0.0), Eigen::Vector3d(4.35, 7.65, kWallHeight), wall, r101);
  b.add_box(Eigen::Vector3d(2.6, 6.7, 0.0), Eigen::Vector3d(4.0, 7.4, 0.75), materials::wood);
  b.add_box(Eigen::Vector3d(0.4, 6.95, 0.0), Eigen::Vector3d(1.3, 7.45, 1.9), materials::metal);
  add_chair(b, at(3.1, 6.2, 0.0) * rz_deg(90.0));
  // Room 102: walls, a shelf and a table.
  const int r102 = b.new_surface();
  b.add_box(Eigen::Vector3d(3.0, -3.5, 0.0), Eigen::Vector3d(3.15, -0.15, kWallHeight), wall, r102);
  b.add_box(Eigen::Vector3d(6.85, -3.5, 0.0), Eigen::Vector3d(7.0, -0.15, kWallHeight), wall, r102);
  b.add_box(Eigen::Vector3d(3.0, -3.65, 0.0), Eigen::Vector3d(7.0, -3.5, kWallHeight), wall, r102);
  b.add_box(Eigen::Vector3d(3.3, -3.45, 0.0), Eigen::Vector3d(5.0, -3.1, 2.0), materials::wood);
  b.add_box(Eigen::Vector3d(5.4, -2.6, 0.0), Eigen::Vector3d(6.6, -1.8, 0.74), materials::wood);

  // Fixed clutter by the objects: a bin beside door_101 (its corner inside the door's area), a
  // radiator and a plant by the window, a bench by the extinguisher.
  add_bin(b, north_wall(2.0) * at(0.75, -0.25, 0.0), 0.15, 0.42, materials::black_plastic);
  const Eigen::Isometry3d win = north_wall(7.5);
  b.add_box(win * at(0.0, -0.06, 0.45), Eigen::Vector3d(1.0, 0.08, 0.6), Material{0.7, false});
  b.add_cylinder(win * at(-1.05, -0.3, 0.225), 0.18, 0.45, Material{0.3, false});
  b.add_sphere(win * Eigen::Vector3d(-1.05, -0.3, 0.85), 0.3, Material{0.5, false});
  b.add_box(north_wall(11.0) * at(1.2, -0.25, 0.225), Eigen::Vector3d(1.2, 0.4, 0.45), materials::wood);
}

}  // namespace

const char* to_string(Model m) {
  switch (m) {
    case Model::door: return "door";
    case Model::window: return "window";
    case Model::extinguisher: return "extinguisher";
    case Model::box: return "box";
    case Model::chair: return "chair";
  }
  return "?";
}

const char* to_string(AreaStyle a) {
  switch (a) {
    case AreaStyle::standard: return "standard";
    case AreaStyle::tight: return "tight";
  }
  return "?";
}

AreaStyle area_style_from_string(const std::string& name) {
  for (AreaStyle a : {AreaStyle::standard, AreaStyle::tight})
    if (name == to_string(a)) return a;
  throw Error(fmt::format("areas '{}': expected standard or tight", name));
}

Model model_from_string(const std::string& name) {
  for (Model m : {Model::door, Model::window, Model::extinguisher, Model::box, Model::chair})
    if (name == to_string(m)) return m;
  throw Error(fmt::format("scene '{}': expected one of door, window, extinguisher, box, chair", name));
}

const ObjectSetup& World::object(const std::string& id) const {
  std::string known;
  for (const auto& o : objects) {
    if (o.id == id) return o;
    known += (known.empty() ? "" : ", ") + o.id;
  }
  throw Error(fmt::format("synthetic world: no object '{}' (known: {})", id, known));
}

const RobotSetup& World::robot(const std::string& name) const {
  std::string known;
  for (const auto& r : robots) {
    if (r.name == name) return r;
    known += (known.empty() ? "" : ", ") + r.name;
  }
  throw Error(fmt::format("synthetic world: no robot '{}' (known: {})", name, known));
}

World standard_world(const std::vector<std::string>& models, int robots, std::uint64_t seed, const PoseNoise& noise,
                     const WorldOptions& options) {
  if (robots < 1 || robots > 99) throw Error(fmt::format("robots: {} is not in 1..99", robots));
  World world;
  world.noise = noise;
  add_building(world.building);

  std::vector<Model> wanted;
  for (const auto& name : models) {
    const Model m = model_from_string(name);
    if (std::find(wanted.begin(), wanted.end(), m) != wanted.end())
      throw Error(fmt::format("scene '{}' is listed twice", name));
    wanted.push_back(m);
  }
  auto want = [&](Model m) { return std::find(wanted.begin(), wanted.end(), m) != wanted.end(); };

  if (want(Model::door)) {
    world.objects.push_back(door_object("door_101", north_wall(2.0), true));
    world.objects.push_back(door_object("door_102", south_wall(5.0), false));
  }
  if (want(Model::window)) {
    ObjectSetup o;
    o.id = "window_201";
    o.model = Model::window;
    o.W_T_F = north_wall(7.5);
    // Frame, sill and sashes open to 90 deg; the wall face lies mid-cell.
    o.area = area_in(o.W_T_F, {0.0, -0.32, 1.5}, {1.4, 0.8, 1.3});
    o.grid = {7, 5, 10};
    o.labels = {"open", "closed"};
    o.stop = stop_facing(o.W_T_F, 0.0, -2.6, 0.0, 0.0);
    world.objects.push_back(o);
  }
  if (want(Model::extinguisher)) {
    ObjectSetup o;
    o.id = "extinguisher_301";
    o.model = Model::extinguisher;
    o.W_T_F = north_wall(11.0);
    // Bracket, body, valve, and what stands in front, down to a chair's seat (0.4 m): with the area
    // from 0.7 m, only a chair's open back was in it, the extinguisher showing through, and it
    // passed for `present` (docs/patrol.md).
    o.area = area_in(o.W_T_F, {0.0, -0.25, 0.95}, {0.6, 0.6, 1.1});
    o.grid = {7, 5, 14};
    if (options.areas == AreaStyle::tight) {
      // As a facility engineer draws it: 0.35 m deep, around body (x -0.08..0.08, y down to -0.18,
      // z 0.80..1.34), bracket, valve and lever (to x 0.11, z 1.455) with a margin of 5 cm or more.
      // Cells of 6.4 x 7 x 6.7 cm; the wall face lies mid-cell (the last half cell behind it), so
      // the area reaches 0.315 m out.
      o.area = area_in(o.W_T_F, {0.0, -0.14, 1.15}, {0.45, 0.35, 0.8});
      o.grid = {7, 5, 12};
    }
    o.labels = {"present", "missing", "obstructed"};
    o.stop = stop_facing(o.W_T_F, 0.0, -2.4, 0.0, 0.0);
    world.objects.push_back(o);
  }
  if (want(Model::box)) {
    ObjectSetup o;
    o.id = "box_401";
    o.model = Model::box;
    o.W_T_F = at(15.5, 1.2, 0.0);
    o.area = area_in(o.W_T_F, {0.0, 0.0, 0.33}, {1.2, 1.2, 0.6});
    o.grid = {7, 7, 5};
    o.labels = {"present"};
    o.stop = stop_facing(o.W_T_F, -3.2, 0.0, 0.0, 0.0);
    world.objects.push_back(o);
  }
  if (want(Model::chair)) {
    ObjectSetup o;
    o.id = "chair_501";
    o.model = Model::chair;
    o.W_T_F = at(15.5, 2.9, 0.0) * rz_deg(180.0);
    o.area = area_in(o.W_T_F, {0.0, 0.0, 0.53}, {2.0, 2.0, 1.0});  // a chair lying on its back reaches ~0.95 m
    o.grid = {7, 7, 5};
    o.labels = {"present"};
    o.stop = stop_facing(o.W_T_F, -3.2, 0.0, 0.0, 0.0);
    world.objects.push_back(o);
  }

  // Robots: one nominal mount; each robot's real mount is off by a small fixed bias.
  std::mt19937_64 rng(mix_seed(seed, 0x726f626f7473ULL));
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Eigen::Isometry3d nominal = pose_from_xyz_rpy_deg({0.15, 0.0, 1.05}, {-90.0, 0.0, -90.0});
  for (int k = 1; k <= robots; ++k) {
    RobotSetup r;
    r.name = fmt::format("r{}", k);
    r.R_T_S_nominal = nominal;
    const Eigen::Vector3d dt(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Vector3d drpy(gauss(rng), gauss(rng), gauss(rng));
    r.R_T_S_true = nominal;
    r.R_T_S_true.translation() += noise.extrinsic_xyz * dt;
    r.R_T_S_true.linear() = rotation_from_rpy_deg(noise.extrinsic_rpy_deg * drpy) * nominal.linear();
    world.robots.push_back(r);
  }
  return world;
}

ObjectState sample_state(const ObjectSetup& object, const std::string& label, Split split, std::mt19937_64& rng,
                         int variant) {
  if (std::find(object.labels.begin(), object.labels.end(), label) == object.labels.end()) {
    std::string known;
    for (const auto& l : object.labels) known += (known.empty() ? "" : ", ") + l;
    throw Error(fmt::format("object {}: no label '{}' (labels: {})", object.id, label, known));
  }
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto between = [&](double a, double b) { return a + (b - a) * uniform(rng); };
  ObjectState s;
  s.label = label;
  switch (object.model) {
    case Model::door: {
      // Labels name the nearest of 0, 22.5, ..., 90 deg.
      const double nominal = label == "closed" ? 0.0 : std::stod(label.substr(5));
      if (split == Split::train) {
        s.angle_deg = nominal == 0.0 ? 0.0 : std::clamp(nominal + between(-2.0, 2.0), 0.0, 90.0);
      } else if (nominal == 0.0) {
        s.angle_deg = uniform(rng) < 0.5 ? 0.0 : between(0.0, 11.2);
      } else {
        s.angle_deg = between(nominal - 11.2, std::min(90.0, nominal + 11.2));
      }
      s.W_T_O = door_leaf_pose(object.W_T_F, s.angle_deg, door_geometry(object));
      break;
    }
    case Model::window: {
      if (label == "open") {
        // Sashes are opened wide (templates recorded with them fully open); in use, anywhere from
        // a quarter open.
        const double lo = split == Split::train ? 60.0 : 25.0;
        const int pick = static_cast<int>(uniform(rng) * 3.0);
        const int which = variant >= 0 ? variant % 3 : pick;  // left, right or both
        if (which != 1) s.left = {true, between(lo, 90.0)};
        if (which != 0) s.right = {true, between(lo, 90.0)};
      }
      break;
    }
    case Model::extinguisher: {
      if (label == "obstructed") {
        if (split == Split::train)
          throw Error(fmt::format("object {}: 'obstructed' is inferred by elimination and never recorded for train",
                                  object.id));
        static const char* const kinds[] = {"box", "bin", "chair", "person"};
        s.occluder = kinds[std::min(3, static_cast<int>(uniform(rng) * 4.0))];
      }
      break;
    }
    case Model::box: {
      // Resting on any face at any yaw, a third of the time tilted (leaning on something).
      static const Eigen::Vector3d faces[] = {{0, 0, 0}, {90, 0, 0}, {-90, 0, 0}, {0, 90, 0}, {0, -90, 0}, {180, 0, 0}};
      const Eigen::Vector3d face = faces[std::min(5, static_cast<int>(uniform(rng) * 6.0))];
      Eigen::Matrix3d R = rotation_from_rpy_deg({0.0, 0.0, between(-180.0, 180.0)}) * rotation_from_rpy_deg(face);
      if (uniform(rng) < 0.3) {
        const double a = between(0.0, 2.0 * std::numbers::pi);
        R = Eigen::AngleAxisd(between(10.0, 35.0) * std::numbers::pi / 180.0,
                              Eigen::Vector3d(std::cos(a), std::sin(a), 0.0))
                .toRotationMatrix() *
            R;
      }
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = R;
      Scene probe;
      add_carton(probe, T, {0.40, 0.30, 0.25});
      T.translation() = Eigen::Vector3d(between(-0.15, 0.15), between(-0.15, 0.15), -lowest_z(probe));
      s.W_T_O = object.W_T_F * T;
      break;
    }
    case Model::chair: {
      // Upright at any yaw; or leaning back on its rear legs; or lying on its back.
      const double pick = uniform(rng);
      Eigen::Matrix3d R = rotation_from_rpy_deg({0.0, 0.0, between(-180.0, 180.0)});
      if (pick > 0.8) R = R * rotation_from_rpy_deg({0.0, -90.0, 0.0});
      else if (pick > 0.6) R = R * rotation_from_rpy_deg({0.0, -between(8.0, 20.0), 0.0});
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = R;
      Scene probe;
      add_chair(probe, T);
      T.translation() = Eigen::Vector3d(between(-0.15, 0.15), between(-0.15, 0.15), -lowest_z(probe));
      s.W_T_O = object.W_T_F * T;
      break;
    }
  }
  return s;
}

void add_object(Scene& scene, const ObjectSetup& object, const ObjectState& state, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto between = [&](double a, double b) { return a + (b - a) * uniform(rng); };
  const Eigen::Isometry3d& F = object.W_T_F;
  switch (object.model) {
    case Model::door: add_door(scene, F, state.angle_deg, door_geometry(object)); break;
    case Model::window: add_window(scene, F, state.left, state.right); break;
    case Model::extinguisher: {
      add_extinguisher(scene, F, state.label != "missing");
      if (state.occluder.empty()) break;
      // Something standing between the robot and the extinguisher, its front within the area.
      const double x = between(-0.12, 0.12);
      const double gap = between(0.04, 0.25);  // from the wall to its back
      if (state.occluder == "box") {
        const Eigen::Vector3d size(between(0.45, 0.6), between(0.35, 0.5), between(1.25, 1.55));
        add_carton(scene, F * at(x, -gap - size.y() / 2, size.z() / 2) * rz_deg(between(-10.0, 10.0)), size);
      } else if (state.occluder == "bin") {
        const double r = between(0.26, 0.32);
        add_bin(scene, F * at(x, -gap - r, 0.0), r, between(1.2, 1.4), Material{between(0.05, 0.6), false});
      } else if (state.occluder == "chair") {
        add_chair(scene, F * at(x, -gap - 0.25, 0.0) * rz_deg(-90.0 + between(-25.0, 25.0)), between(1.2, 1.35));
      } else {
        add_person(scene, F * at(x, -gap - 0.15, 0.0) * rz_deg(between(-180.0, 180.0)), between(1.6, 1.9),
                   Material{between(0.05, 0.7), false});
      }
      break;
    }
    case Model::box: add_carton(scene, *state.W_T_O, {0.40, 0.30, 0.25}); break;
    case Model::chair: add_chair(scene, *state.W_T_O); break;
  }
}

SynthFrame render_object_frame(const World& world, const FrameRequest& req) {
  const ObjectSetup& object = world.object(req.object);
  const RobotSetup& robot = world.robot(req.robot);
  std::mt19937_64 rng(mix_seed(req.seed, 0x6672616d65ULL));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto between = [&](double a, double b) { return a + (b - a) * uniform(rng); };

  SynthFrame out;
  out.truth.state = req.state ? *req.state : sample_state(object, req.label, req.split, rng, req.variant);
  Scene scene = world.building;
  // A line-of-sight occluder is placed once the sensor's true pose is known (below); in-area ones
  // by add_object, as the seed did.
  const bool line_of_sight = req.occluders.placement == OccluderPlacement::line_of_sight &&
                             object.model == Model::extinguisher && !out.truth.state.occluder.empty();
  if (line_of_sight) {
    req.occluders.validate();
    ObjectState without = out.truth.state;
    without.occluder.clear();
    add_object(scene, object, without, rng);
  } else {
    add_object(scene, object, out.truth.state, rng);
  }
  for (const ObjectSetup& other : world.objects) {
    if (other.id == object.id) continue;
    const std::string& label = other.labels[std::min(other.labels.size() - 1,
                                                     static_cast<std::size_t>(uniform(rng) * other.labels.size()))];
    const auto given = req.other_states.find(other.id);
    add_object(scene, other, given != req.other_states.end() ? given->second : sample_state(other, label, Split::test, rng),
               rng);
  }
  // Wall objects have the corridor at y < 0 of F; box and chair have the robot at x = -3.2.
  const bool on_wall = object.model == Model::door || object.model == Model::window || object.model == Model::extinguisher;
  if (uniform(rng) < req.clutter_probability) {
    Eigen::Vector2d p;
    do {
      p = on_wall ? Eigen::Vector2d(between(-1.8, 1.8), between(-1.5, -0.2))
                  : Eigen::Vector2d(between(-2.0, 1.5), between(-1.5, 1.5));
    } while (!on_wall && p.cwiseAbs().maxCoeff() < 0.8);  // not on top of the box or chair
    const Eigen::Vector3d size(between(0.25, 0.6), between(0.2, 0.45), between(0.15, 0.5));
    add_carton(scene, object.W_T_F * at(p.x(), p.y(), size.z() / 2) * rz_deg(between(-180.0, 180.0)), size);
  }
  if (req.split == Split::test && uniform(rng) < req.person_probability) {
    // A passer-by, but never in the line of sight: a person hiding the object would make the frame's
    // true state "obstructed", not its label (the obstructed label has its own person occluder).
    const Eigen::Vector2d eye = object.stop.translation().head<2>();
    const Eigen::Vector2d target = object.area.center.head<2>();
    const auto clear_of_sight = [&](const Eigen::Vector2d& q) {
      const Eigen::Vector2d d = target - eye;
      const double t = std::clamp((q - eye).dot(d) / d.squaredNorm(), 0.0, 1.0);
      return (q - (eye + t * d)).norm() > 0.25 + 0.5 * object.area.size.head<2>().maxCoeff();
    };
    for (int attempt = 0; attempt < 50; ++attempt) {
      const Eigen::Vector2d p = on_wall ? Eigen::Vector2d(between(-1.5, 1.5), between(-1.8, -0.3))
                                        : Eigen::Vector2d(between(-2.2, 1.0), between(-1.2, 1.2));
      const Eigen::Isometry3d W_T_P = object.W_T_F * at(p.x(), p.y(), 0.0) * rz_deg(between(-180.0, 180.0));
      if (!clear_of_sight(W_T_P.translation().head<2>())) continue;
      add_person(scene, W_T_P, 1.72 + 0.08 * gauss(rng), Material{between(0.05, 0.7), false});
      out.truth.person = true;
      break;
    }
  }

  // Where the robot really stops, where it believes it is, and where its sensor really looks from.
  const PoseNoise& n = world.noise;
  const Eigen::Isometry3d W_T_R_true =
      object.stop * at(n.stop_xy * gauss(rng), n.stop_xy * gauss(rng), 0.0) * rz_deg(n.stop_yaw_deg * gauss(rng));
  const Eigen::Isometry3d W_T_R_believed = W_T_R_true *
                                           at(n.localisation_xy * gauss(rng), n.localisation_xy * gauss(rng), 0.0) *
                                           rz_deg(n.localisation_yaw_deg * gauss(rng));
  const Eigen::Isometry3d W_T_S_true = W_T_R_true * req.R_T_S_true.value_or(robot.R_T_S_true);

  if (line_of_sight) {
    // Its own stream: the number of placements tried does not shift the sensor noise.
    std::mt19937_64 occluder_rng(mix_seed(req.seed, 0x6f63636c756465ULL));
    const Scene shape = occluder_shape(out.truth.state.occluder, occluder_rng);
    const PlacedOccluder placed = place_on_line_of_sight(scene, world.building, shape, object.W_T_F, object.area,
                                                         W_T_S_true, req.sensor, req.occluders, occluder_rng);
    scene.append(placed.scene);
    out.truth.state.occluder_distance = placed.distance;
    out.truth.state.hidden_share = placed.hidden_share;
  }

  out.frame = render(scene, W_T_S_true, req.sensor, rng);
  out.frame.W_T_S = W_T_R_believed * robot.R_T_S_nominal;
  out.frame.stamp = req.stamp;
  out.frame.source = fmt::format("synth:{}/{}/{}#{}", object.id, req.label, robot.name, req.seed);
  out.truth.object = object.id;
  out.truth.model = to_string(object.model);
  out.truth.robot = robot.name;
  out.truth.stamp = req.stamp;
  out.truth.base_pose = W_T_R_believed;
  out.truth.sensor_pose = W_T_S_true;
  return out;
}

SynthFrame render_object_frame(const FrameRequest& request) { return render_object_frame(standard_world(), request); }

}  // namespace cbostm::synth
