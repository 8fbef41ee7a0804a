#pragma once
// The anomaly detector: observations of the site's objects in, alert events out. Plain library code
// with no storage of its own beyond one small track per object, so a patrol's memory stays flat and
// the map can save and restore the tracks with each frame. Rules in docs/patrol.md.
#include <cbostm/match/site.hpp>

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cbostm {

enum class AnomalyKind { missing, obstructed, unexpected_state, moved, rotated, unknown };
inline constexpr std::size_t kAnomalyKinds = 6;
[[nodiscard]] const char* to_string(AnomalyKind k);
// Throws cbostm::Error for a name that is none of the kinds.
[[nodiscard]] AnomalyKind anomaly_kind_from_string(std::string_view name);

// Local time of day for the `during` windows: a fixed offset from UTC (testable, and what a site in
// one time zone without daylight saving needs), or the process's time zone (TZ) when unset.
struct LocalClock {
  std::optional<int> utc_offset_minutes;
  [[nodiscard]] int minute_of_day(double unix_seconds) const;  // 0..1439
};

// One object as one frame showed it.
struct ObjectObservation {
  std::int64_t id = 0;  // the map's observation id; alert events list the ids behind them
  std::string object_id;
  double stamp = 0.0;   // [s since the Unix epoch]
  std::string robot;
  std::string label;    // the classifier's answer (on_reject when rejected)
  std::string state;    // ObjectSpec::state_of(label)
  std::optional<Eigen::Isometry3d> W_T_O;  // from the pose estimator, when it ran
  // Where the object belongs: the W_T_O of the reference cloud the pose was estimated against (the
  // object as it stood when the reference was recorded). When given it becomes the track's reference.
  std::optional<Eigen::Isometry3d> expected_W_T_O;
};

// What one observation shows, before any confirmation.
struct Finding {
  AnomalyKind kind;
  std::string detail;  // e.g. "state open, expected closed during 20:00-07:00"
};

struct AlertEvent {
  enum class Type { raised, cleared };
  Type type = Type::raised;
  std::string object_id;
  AnomalyKind kind = AnomalyKind::unknown;
  double stamp = 0.0;                  // of the observation that confirmed it
  std::string robot;                   // that observation's robot
  std::string state;                   // the state it showed
  std::string detail;                  // why (raised) or what was seen (cleared)
  std::vector<std::int64_t> evidence;  // the `confirm` consecutive observations behind the event
};
[[nodiscard]] const char* to_string(AlertEvent::Type t);

// Confirmation state of one kind of anomaly on one object.
struct KindTrack {
  bool open = false;                   // an alert is raised and not yet cleared
  int streak = 0;                      // consecutive observations towards flipping `open`
  std::vector<std::int64_t> evidence;  // their ids (at most `confirm`)
  std::string detail;                  // of the first observation of the streak
};

struct ObjectTrack {
  std::array<KindTrack, kAnomalyKinds> kinds;  // indexed by AnomalyKind
  // Where the object belongs, for moved/rotated: the last expected_W_T_O observed, else the one
  // given by set_reference(), else the first pose seen while the object was in order.
  std::optional<Eigen::Isometry3d> reference;
  [[nodiscard]] KindTrack& of(AnomalyKind k) { return kinds[static_cast<std::size_t>(k)]; }
  [[nodiscard]] const KindTrack& of(AnomalyKind k) const { return kinds[static_cast<std::size_t>(k)]; }
};

// The anomalies one observation of `object` shows at local `minute_of_day`, given the object's
// reference pose. At most one of missing / obstructed / unknown / unexpected_state (they come from
// the state), plus moved and rotated when the state is in order and a pose, a reference and a
// tolerance are there. Never moved/rotated for a hinged object: its pose is estimated as a turn about
// the hinge, i.e. its opening, which the state already judges.
[[nodiscard]] std::vector<Finding> assess(const ObjectSpec& object, const ObjectObservation& obs,
                                          const std::optional<Eigen::Isometry3d>& reference, int minute_of_day);

class AnomalyDetector {
 public:
  // `site` must outlive the detector.
  explicit AnomalyDetector(const Site& site, LocalClock clock = {});

  // Feeds one observation (in time order per object) and returns the alerts it raises or clears.
  // An alert of a kind is raised after `confirm` consecutive observations showing it, and cleared
  // after `confirm` consecutive observations not showing it; observations without a pose (or of a
  // hinged object, or not in order) leave moved/rotated as they are. Throws cbostm::Error for an
  // object the site does not know.
  std::vector<AlertEvent> observe(const ObjectObservation& obs);

  [[nodiscard]] const std::map<std::string, ObjectTrack>& tracks() const { return tracks_; }
  [[nodiscard]] ObjectTrack track(const std::string& object_id) const;
  // Puts back a track saved earlier (after a restart).
  void restore(const std::string& object_id, ObjectTrack track);
  void set_reference(const std::string& object_id, const Eigen::Isometry3d& W_T_O);

 private:
  const Site& site_;
  LocalClock clock_;
  std::map<std::string, ObjectTrack> tracks_;
};

}  // namespace cbostm
