#pragma once
// The site file: which robots patrol, and which objects they inspect. Schema in docs/site-file.md.
#include <cbostm/core/area.hpp>
#include <cbostm/core/hinge.hpp>
#include <cbostm/io/depth_image.hpp>

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cbostm {

// The most cells an object's grid (nx * ny * nz, each 1..1024) may have, shift search or not: a
// template of it is about 1 MB of bits (9 MB with its shifted copies), and the shift search's
// half-cell counts of any such grid stay under 17 M. Grids in use have hundreds to a few thousand.
inline constexpr long kMaxGridCells = 1L << 20;

// How a signature is compared with a template.
enum class Scoring {
  agreement,  // the seed's: fraction of all N bits on which the two agree (1-1 and 0-0)
  jaccard,    // occupied-weighted: |A and B| / |A or B|, blind to the many empty cells
  discriminative,  // agreement with each voxel weighted by how much it tells the labels apart
  automatic,  // site file `auto`: one of the three, chosen per object from its templates (choose_scoring)
};
[[nodiscard]] const char* to_string(Scoring s);

// The key of a per-label `reject_below` map that stands for the labels not listed.
inline constexpr const char* kOtherLabels = "others";

// Site file `reject_below`: when a best match counts as "none of the known shapes".
struct RejectRule {
  enum class Kind { never, fixed, automatic };
  Kind kind = Kind::never;  // for every label alike; with per_label, for the labels not listed
  double threshold = 0.0;   // for Kind::fixed, in [0, 1]
  // `reject_below: {LABEL: number|auto, ..., others: number|auto}`: a best match of a listed label
  // is judged against that label's own threshold, `auto` from that label's templates alone; the
  // labels not listed against `others` (`auto`: from all the templates, as `reject_below: auto`),
  // or never without it. For an object with one tight shape (a closed window, an empty extinguisher
  // bracket) beside shapes that spread wider (a window open in any of its ways, an extinguisher
  // seen from badly localised robots).
  struct PerLabel {
    std::string label;
    Kind kind = Kind::fixed;  // fixed or automatic
    double threshold = 0.0;
  };
  std::vector<PerLabel> per_label;
};

struct RobotSpec {
  std::string name;
  Eigen::Isometry3d R_T_S = Eigen::Isometry3d::Identity();  // sensor pose on the robot base
  // For depth images taken by this robot's sensor (site keys sensor.intrinsics, sensor.depth_scale).
  std::optional<PinholeIntrinsics> intrinsics;
  std::optional<double> depth_scale;  // metres per unit
};

// A local time window "HH:MM-HH:MM", minutes since midnight; may cross midnight (start > end).
struct TimeWindow {
  int start_minute = 0;
  int end_minute = 0;
  [[nodiscard]] bool contains(int minute_of_day) const {
    return start_minute <= end_minute ? (minute_of_day >= start_minute && minute_of_day < end_minute)
                                      : (minute_of_day >= start_minute || minute_of_day < end_minute);
  }
};

// What the anomaly detector expects of an object (site file key `expect`).
struct Expectation {
  std::vector<std::string> states;          // allowed states; empty = any state
  std::vector<TimeWindow> during;           // when the expectation holds; empty = always
  std::optional<double> position_tolerance;  // [m] beyond it the object has moved
  std::optional<double> rotation_tolerance;  // [deg] beyond it the object has turned
  int confirm = 2;                           // consecutive observations to raise or clear an alert
};

// How an object's pose is searched for (site file key `pose`); see docs/pose.md.
struct PoseSpec {
  enum class Search { full, yaw, nearby };
  Search search = Search::full;  // full: any orientation; yaw: upright objects; nearby: small changes only
  // Use where the sensor was to rule out poses that show it the back of a surface. Off for objects
  // built of parts thinner than ~3x the depth noise (chair legs), whose points scatter behind them.
  bool viewpoint = true;
  std::optional<double> min_fitness;  // below it "no pose"; default 0.5, 0.25 for hinged objects
};

struct ObjectSpec {
  std::string id;
  std::string model;  // metrics are aggregated per model
  AreaBox area;
  GridShape grid;
  std::vector<std::string> labels;  // report order
  std::uint32_t min_points = 1;     // points for a voxel to count as occupied
  // Fewer points than this in the area and the frame is taken not to show the object at all.
  std::uint32_t min_area_points = 20;
  RejectRule reject_below;
  std::string on_reject = "unknown";  // a label of `labels`, or "unknown"
  Scoring scoring = Scoring::automatic;
  // Match at the area moved by -1/0/+1 half cell along its x and y too, keeping each template's
  // best (site file key `shift_search`): absorbs a few centimetres of localisation error.
  bool shift_search = true;
  // Match only the cells the frame saw (site file key `visibility`): needs an organised frame and
  // templates recorded with their sight (docs/method.md#visibility); off, every cell counts, as in
  // the seed's method.
  bool visibility = true;
  // Of the cells every template saw, the share a frame may not see before the object is reported
  // obstructed (its `obstructed` label, or on_reject) whatever the best match (site file key
  // `obstructed_above`, in [0, 1]; 1 turns the finding off). Unset: obstruction_limit().
  std::optional<double> obstructed_above;
  // Chosen on simulated seeds for objects with an `obstructed` label (docs/method.md#visibility);
  // for the others, whose frames were never obstructed in any data measured, half the area.
  static constexpr double kObstructedAboveWithLabel = 0.05;
  static constexpr double kObstructedAboveOtherwise = 0.5;
  [[nodiscard]] double obstruction_limit() const {
    return obstructed_above.value_or(has_label("obstructed") ? kObstructedAboveWithLabel : kObstructedAboveOtherwise);
  }
  // The object state estimator: label -> state (site file key `states`); a label not listed is its own state.
  std::map<std::string, std::string> states;
  std::optional<Expectation> expect;
  std::optional<Hinge> hinge;
  PoseSpec pose;
  int line = 0;  // where the object starts in the site file, for messages

  [[nodiscard]] bool has_label(const std::string& label) const;
  // A hinge with `angles`: a measured opening decides the label (cbostm::Inspector).
  [[nodiscard]] bool label_from_opening() const { return hinge && !hinge->angles.empty(); }
  [[nodiscard]] std::string state_of(const std::string& label) const;
};

struct Site {
  std::filesystem::path path;
  // The TF frame the areas and robot poses are in (site file key `world_frame`): rosbags look the
  // sensor up in it.
  std::string world_frame = "map";
  std::vector<RobotSpec> robots;
  std::vector<ObjectSpec> objects;

  // Throw cbostm::Error naming the site file and listing the known ids.
  [[nodiscard]] const ObjectSpec& object(const std::string& id) const;
  [[nodiscard]] const RobotSpec& robot(const std::string& name) const;
  // W_T_S = W_T_R * R_T_S: the sensor's pose in the world from the pose W_T_R of robot `name`'s base
  // and the sensor's mount on it (throws as robot() does for a robot the site does not list).
  [[nodiscard]] Eigen::Isometry3d sensor_pose(const std::string& name, const Eigen::Isometry3d& W_T_R) const;
  [[nodiscard]] const ObjectSpec* find_object(const std::string& id) const;
};

// Parses and validates a site file. Unknown, missing, mistyped and out-of-range keys throw
// cbostm::Error as "FILE:LINE: KEY: what is wrong".
[[nodiscard]] Site load_site(const std::filesystem::path& path);

// A fingerprint of what a signature depends on (area, grid, min_points): templates recorded under
// another fingerprint are refused.
[[nodiscard]] std::string area_fingerprint(const ObjectSpec& object);

}  // namespace cbostm
