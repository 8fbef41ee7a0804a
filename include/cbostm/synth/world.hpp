#pragma once
// The simulated building: a 4 m wide hall with rooms behind two doors, a window, an extinguisher,
// a box and a chair, each with its area of interest and the stop the patrol plan inspects it from;
// the robots that patrol it; and one call that renders what a robot sees at a stop.
//
//   World world = standard_world();                     // every object, 3 robots, seed 1
//   SynthFrame f = render_object_frame(world, {.object = "door_101", .label = "open_45", .seed = 7});
//   cbostm::write_pcd("x.pcd", f.frame);                // VIEWPOINT = the pose the robot believes
#include <cbostm/core/area.hpp>
#include <cbostm/core/frame.hpp>
#include <cbostm/synth/objects.hpp>
#include <cbostm/synth/occlusion.hpp>
#include <cbostm/synth/scene.hpp>
#include <cbostm/synth/sensor_model.hpp>

#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace cbostm::synth {

// How far reality strays from the plan, as standard deviations.
struct PoseNoise {
  double stop_xy = 0.05;        // [m] the robot does not stop exactly where planned
  double stop_yaw_deg = 3.0;
  double localisation_xy = 0.03;  // [m] where the robot believes it is, against where it is
  double localisation_yaw_deg = 1.5;
  double extrinsic_xyz = 0.01;    // [m] per robot, fixed: true sensor mount against the nominal one
  double extrinsic_rpy_deg = 1.0;
};

struct RobotSetup {
  std::string name;
  Eigen::Isometry3d R_T_S_nominal = Eigen::Isometry3d::Identity();  // written to site.yaml
  Eigen::Isometry3d R_T_S_true = Eigen::Isometry3d::Identity();     // rendered with
};

enum class Model { door, window, extinguisher, box, chair };
[[nodiscard]] const char* to_string(Model m);
// "door", "window", ... ; throws cbostm::Error for another name.
[[nodiscard]] Model model_from_string(const std::string& name);

struct ObjectSetup {
  std::string id;
  Model model = Model::door;
  // Wall objects: the wall frame F (see objects.hpp). Box and chair: the nominal place on the floor,
  // x along the robot's line of sight.
  Eigen::Isometry3d W_T_F = Eigen::Isometry3d::Identity();
  bool hinge_left = true;  // doors
  AreaBox area;
  GridShape grid;
  std::vector<std::string> labels;
  Eigen::Isometry3d stop = Eigen::Isometry3d::Identity();  // planned base pose W_T_R to inspect it from
};

// How the areas of interest are drawn.
enum class AreaStyle {
  // The sample site: the extinguisher area reaches 0.55 m out from the wall and down to 0.4 m, so
  // that an in-area occluder's front lies inside it.
  standard,
  // The extinguisher area drawn around the extinguisher as a facility engineer would: 0.45 x 0.35 x
  // 0.8 m (grid 7x5x12) around body and bracket; what stands in front of it is mostly outside.
  tight,
};
[[nodiscard]] const char* to_string(AreaStyle a);
// "standard" or "tight"; throws cbostm::Error for another name.
[[nodiscard]] AreaStyle area_style_from_string(const std::string& name);

struct WorldOptions {
  AreaStyle areas = AreaStyle::standard;  // doors and windows are the same in both
};

struct World {
  std::vector<RobotSetup> robots;
  std::vector<ObjectSetup> objects;
  Scene building;  // walls, floors, rooms, fixed furniture; no inspected object
  PoseNoise noise;

  // Throw cbostm::Error listing the known names.
  [[nodiscard]] const ObjectSetup& object(const std::string& id) const;
  [[nodiscard]] const RobotSetup& robot(const std::string& name) const;
};

// The building with the objects of the listed models (door gives door_101 and door_102; window
// window_201; extinguisher extinguisher_301; box box_401; chair chair_501) and robots r1..rN whose
// true extrinsics differ from the nominal one by a bias drawn from `seed`.
[[nodiscard]] World standard_world(const std::vector<std::string>& models = {"door", "window", "extinguisher", "box",
                                                                            "chair"},
                                   int robots = 3, std::uint64_t seed = 1, const PoseNoise& noise = {},
                                   const WorldOptions& options = {});

// site.yaml text for the world (robots with their nominal extrinsics, objects with area, grid,
// labels and the classifier options of their model).
[[nodiscard]] std::string site_yaml(const World& world);

enum class Split { train, test };

// The state of one object in one frame.
struct ObjectState {
  std::string label;
  double angle_deg = 0.0;  // door: exact opening angle
  Sash left, right;        // window
  std::string occluder;    // extinguisher obstructed: box | bin | chair | person
  // Set when the occluder is placed on the line of sight (OccluderPlacement::line_of_sight), NaN
  // otherwise: [m] from the wall face to the occluder's side nearest the wall, and the share of the
  // area's visible surface it hides from the sensor's true pose (occlusion.hpp).
  double occluder_distance = std::numeric_limits<double>::quiet_NaN();
  double hidden_share = std::numeric_limits<double>::quiet_NaN();
  std::optional<Eigen::Isometry3d> W_T_O;  // door: the leaf frame; box: its centre; chair: below the seat
};

// A state with that label. Train frames stay near a label's nominal value (a door set at 45 deg to
// record a template); test frames spread over everything the label stands for (a door at any angle
// nearest 45 deg). `obstructed` is refused for train: it is inferred by elimination.
// `variant` >= 0 picks a label's set-up in turn instead of at random (window open: left, right,
// both sashes), so that a few templates cover them all.
[[nodiscard]] ObjectState sample_state(const ObjectSetup& object, const std::string& label, Split split,
                                       std::mt19937_64& rng, int variant = -1);
// Adds the object in that state to the scene.
void add_object(Scene& scene, const ObjectSetup& object, const ObjectState& state, std::mt19937_64& rng);

struct FrameTruth {
  std::string object;
  std::string model;
  std::string robot;
  double stamp = 0.0;
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();    // W_T_R the robot believed
  Eigen::Isometry3d sensor_pose = Eigen::Isometry3d::Identity();  // true W_T_S rendered from
  ObjectState state;
  bool person = false;  // someone walked through the view
};

struct SynthFrame {
  Frame frame;  // W_T_S = believed base pose * nominal extrinsic; stamp set
  FrameTruth truth;
};

struct FrameRequest {
  std::string object = "door_101";
  std::string label = "closed";
  std::string robot = "r1";
  std::uint64_t seed = 1;  // everything random in the frame follows from it
  Split split = Split::test;
  double stamp = 1765540800.0;  // [s since epoch]
  int variant = -1;                  // see sample_state
  std::optional<ObjectState> state;  // render this state instead of sampling one for `label`
  std::map<std::string, ObjectState> other_states;  // states of other objects (by id); the rest are random
  SensorModel sensor;
  double person_probability = 0.1;   // someone walks by (test split only)
  double clutter_probability = 0.3;  // a box left on the floor near the object
  OccluderOptions occluders;         // where an obstructed extinguisher's occluder stands
  // The mount (R_T_S) to render with instead of the robot's R_T_S_true: a mount drifting over a
  // dataset (MountDrift). The frame's W_T_S still uses the nominal mount, as a robot's would.
  std::optional<Eigen::Isometry3d> R_T_S_true;
};

// Renders what `robot` sees at the object's stop: the whole world with the other objects in random
// states, the robot placed with stop and localisation error, the sensor with its true extrinsic.
[[nodiscard]] SynthFrame render_object_frame(const World& world, const FrameRequest& request);
// The same in standard_world() (every model, 3 robots, seed 1).
[[nodiscard]] SynthFrame render_object_frame(const FrameRequest& request);

// The truth sidecar (NAME.truth.yaml) of a frame.
[[nodiscard]] std::string truth_yaml(const FrameTruth& truth);

}  // namespace cbostm::synth
