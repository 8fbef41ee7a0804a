#pragma once
// The semantic map: the site's objects, every observation of them and every alert, in one SQLite
// database (WAL mode, schema version in PRAGMA user_version, migrated forward on open). Each frame's
// writes go in one transaction, and a frame already committed is known by its path and stamp, so a
// patrol killed at any moment and restarted on the same inputs counts nothing twice. Schema in
// docs/semantic-map.md. SQLite stays inside the library.
#include <cbostm/map/anomaly.hpp>
#include <cbostm/pose/pose_estimate.hpp>
#include <cbostm/match/site.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cbostm {

// One frame the patrol took in: processed ("ok") or refused ("skipped", with the reason).
struct MapFrame {
  std::int64_t id = 0;
  std::string path;
  double stamp = 0.0;  // [s since the Unix epoch]
  std::string robot;
  std::string status = "ok";
  std::string reason;
};

struct MapObservation {
  std::int64_t id = 0;
  std::int64_t frame_id = 0;
  std::string frame;  // its path
  double stamp = 0.0;
  std::string robot;
  std::string object_id;
  std::string model;
  std::string label;
  std::string state;
  double score = 0.0;
  std::string runner_up;  // empty if none
  double runner_up_score = 0.0;
  bool rejected = false;
  std::size_t points = 0;
  std::string truth;  // the label the frame's truth sidecar gives, empty if none
  std::optional<PoseEstimate> pose;
  // What the frame saw of the area (AreaVisibility); nullopt where it could not tell.
  std::optional<double> seen_share, hidden_share;
  std::optional<double> blocker_depth;  // [m] optical depth of what hid it; nullopt if nothing in front did
};

struct MapAlert {
  std::int64_t id = 0;
  std::string object_id;
  std::string kind;  // to_string(AnomalyKind)
  double raised = 0.0;
  std::string raised_robot;
  std::string detail;
  std::optional<double> cleared;  // empty while open
  std::string cleared_robot;
  std::string cleared_detail;
  std::vector<std::int64_t> raised_by;   // observation ids
  std::vector<std::int64_t> cleared_by;  // observation ids
};

// The current state of one object of the site.
struct MapObject {
  std::string id;
  std::string model;
  std::string area;            // "center [x, y, z] size [x, y, z] rpy [r, p, y]"
  std::string expected_state;  // e.g. "closed during 20:00-07:00"; empty = any
  std::optional<MapObservation> last;
  std::vector<MapAlert> open_alerts;
};

// One message of a robot's outbox (docs/fleet.md): a committed frame with its observations and
// alert events, as the body of a fleet message. `seq` counts up per map and is never reused.
struct OutboxMessage {
  std::int64_t seq = 0;
  std::string body;
};

// What a central map made of one fleet message (merge_fleet_message).
struct FleetMerge {
  enum class Status { merged, duplicate, out_of_order, rejected };
  Status status = Status::rejected;
  std::string robot;
  std::int64_t seq = 0;
  std::int64_t last_seq = 0;  // the robot's highest contiguous seq merged: what to acknowledge
  std::string reason;         // why rejected or out of order
};
[[nodiscard]] const char* to_string(FleetMerge::Status s);

// A message as the central map's server received it.
struct FleetIncoming {
  std::string topic;
  std::string robot;  // of its topic
  std::string payload;
};

// A robot a central map has merged messages from.
struct FleetRobot {
  std::string robot;
  std::int64_t last_seq = 0;
  std::int64_t merged = 0;
  double updated = 0.0;  // [s since the Unix epoch] of its last merge
};

struct MapCounts {
  std::size_t frames = 0;   // processed
  std::size_t skipped = 0;  // refused, with a reason
  std::size_t observations = 0;
  std::size_t alerts = 0;
  std::size_t open_alerts = 0;
};

class SemanticMap {
 public:
  static constexpr int kSchemaVersion = 5;
  enum class Access { read_write, read_only };

  // Opens (read_write: creates) the database and migrates it to kSchemaVersion. Throws
  // cbostm::Error naming the file for a file that is not a map, or one from a newer schema.
  // read_write: one writer per map, held by a lock on MAP.lock for the life of the object (a second
  // one is told which process holds it), and the map is checked (PRAGMA quick_check): a damaged
  // one is refused. read_only: waits a few seconds for a map being created; in a directory it may
  // not write to (read-only media) a map closed cleanly (no MAP-wal) is opened immutable.
  explicit SemanticMap(const std::filesystem::path& path, Access access = Access::read_write);
  ~SemanticMap();
  SemanticMap(const SemanticMap&) = delete;
  SemanticMap& operator=(const SemanticMap&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] int schema_version() const;

  // Runs `body` in one transaction: every write in it is committed together, or none is (the
  // exception is rethrown).
  void transaction(const std::function<void()>& body);

  // Writes; call them inside transaction().
  void sync_objects(const Site& site);  // inserts new objects, updates model/area/expected state
  std::int64_t add_frame(const MapFrame& frame);
  std::int64_t add_observation(const MapObservation& obs);  // returns its id
  // A raised event adds an alert; a cleared one closes the open alert of its object and kind.
  std::int64_t apply(const AlertEvent& event);
  void save_track(const std::string& object_id, const ObjectTrack& track);

  // Crash-only bookkeeping (docs/patrol.md): work begun and not finished when the process died.
  // begin_attempt adds one to the count of `subject` and commits it (outside transaction(), before
  // the work), without waiting for the disk: power lost just then costs one more attempt, never a
  // frame. end_attempt forgets it (call it in the transaction that records the work's result).
  [[nodiscard]] int attempts(const std::string& subject) const;
  void begin_attempt(const std::string& subject);
  void end_attempt(const std::string& subject);

  // The fleet, robot side (docs/fleet.md). Once enabled (recorded in the map, so for good), every
  // frame the patrol commits queues one outbox message in the same transaction.
  void enable_outbox();
  [[nodiscard]] bool outbox_enabled() const;
  // The id the outbox's messages carry: a new map (seq from 1 again) is a new id for the server.
  [[nodiscard]] std::string map_id() const;
  // Queues frame `frame_id` as committed, with `events`; call it inside the frame's transaction.
  std::int64_t queue_frame_message(std::int64_t frame_id, const std::vector<AlertEvent>& events);

  // The fleet, central side: merges one message received on `topic` (robot `topic_robot`) whole,
  // with the robot's last seq (its own transaction), or refuses it (recorded in fleet_rejected,
  // never merged). Only the robot's next seq is merged; `site` (may be null: any robot and
  // object) names the robots and objects known.
  FleetMerge merge_fleet_message(const std::string& topic, const std::string& topic_robot, const std::string& payload,
                                 const Site* site);
  // The same for each message of `batch`, in order, in one transaction (one commit for them all;
  // a refused message undoes only itself). Acknowledge what it merged only after it returns.
  std::vector<FleetMerge> merge_fleet_messages(const std::vector<FleetIncoming>& batch, const Site* site);
  [[nodiscard]] std::vector<FleetRobot> fleet_robots() const;
  [[nodiscard]] std::size_t fleet_rejected() const;  // messages refused, counting each time

  [[nodiscard]] bool has_frame(const std::string& path, double stamp) const;
  [[nodiscard]] std::map<std::string, ObjectTrack> load_tracks() const;
  [[nodiscard]] std::vector<MapObject> objects() const;
  // Oldest first; limit = 0: all, else the newest `limit`.
  [[nodiscard]] std::vector<MapObservation> history(const std::string& object_id, std::size_t limit = 0) const;
  [[nodiscard]] std::vector<MapAlert> alerts(bool open_only = false, const std::string& object_id = {}) const;
  // Every observation in time order, one at a time (the map may hold millions).
  void for_each_observation(const std::function<void(const MapObservation&)>& f) const;
  [[nodiscard]] std::vector<MapFrame> skipped_frames() const;
  [[nodiscard]] MapCounts counts() const;

  struct Db;  // the SQLite connection and prepared statements

 private:
  std::filesystem::path path_;
  std::unique_ptr<Db> db_;
};

}  // namespace cbostm
