#pragma once
// The patrol loop for one frame: inspect it (every object in view, its state and, where one of its
// templates keeps a reference cloud, its pose: cbostm::Inspector), feed the anomaly detector, and
// commit the frame, its observations, the alerts and the detector's tracks to the semantic map in
// one transaction. A frame the map already holds is skipped, so a patrol restarted on the same
// inputs after a crash counts nothing twice. Crash-only: before a frame is read, an attempt is
// committed to the map and it is forgotten when the frame's result is; a frame whose attempts
// reach kMaxAttempts (the process died on it that often: a reader crash, the OOM killer) is
// recorded as refused and the run goes on, and the same for a template's reference cloud. Memory
// does not grow with the run: the only state kept is one track per object (and one pose estimator
// per reference file). With the map's outbox enabled, each frame's transaction also queues its
// fleet message. Used by `cboscan patrol` (docs/patrol.md).
#include <cbostm/inspector.hpp>
#include <cbostm/map/anomaly.hpp>
#include <cbostm/map/patrol_input.hpp>
#include <cbostm/map/semantic_map.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include <set>
#include <optional>
#include <string>
#include <vector>

namespace cbostm {

struct PatrolConfig {
  std::string default_robot;  // for frames whose sidecar names none
  LocalClock clock;           // for the `during` windows
};

struct PatrolOutcome {
  enum class Status { processed, skipped, already_in_map };
  Status status = Status::processed;
  std::string reason;  // why it was skipped
  std::string robot;
  std::size_t observations = 0;
  std::vector<AlertEvent> events;  // committed to the map
  // Objects with a reference cloud that got no pose in this frame: "OBJECT: no pose: why".
  std::vector<std::string> no_pose;
  // With processed: what the frame showed, as committed (for a caller that also publishes it).
  std::vector<ObjectInspection> objects;
};
[[nodiscard]] const char* to_string(PatrolOutcome::Status s);

// A frame that is not a file (a ROS message, a bag's message): what the map records it by.
struct StreamFrameInfo {
  std::string key;   // how the map knows the frame, e.g. "/camera/depth/points@1765540800.250000000"
  double stamp = 0;  // [s since the Unix epoch]
  std::string robot;  // empty: the runner's default robot
  std::string truth_object, truth_label;  // what it truly shows, where known (a bag's truth file)
};

class PatrolRunner {
 public:
  // Deaths of the process on one frame (or reference cloud) before it is refused. 2, not 1: a
  // patrol killed once by an operator or a power cut in the middle of a good frame retries it.
  static constexpr int kMaxAttempts = 2;

  // All four must outlive the runner. Restores the detector's tracks from the map.
  PatrolRunner(const Site& site, TemplateStore& store, SemanticMap& map, PatrolConfig config = {});

  // Re-reads the template store if a file changed (the store's problems() list refused files).
  // Returns true if it reloaded.
  bool refresh_templates();

  // Never throws for bad input in the frame (unreadable, nothing in view, unknown robot, a reader or
  // classifier failure of any kind): the frame is recorded as skipped with the reason. Throws
  // cbostm::Error when the map cannot be written.
  PatrolOutcome process(const PatrolFrameInfo& frame);
  // A frame already in memory (a ROS message, a bag's message: cbostm::BagReader, cbostm_node), seen
  // from W_T_S. The same bookkeeping (attempts, skip with the reason, nothing twice for a key and
  // stamp the map holds) with `info.key` in place of the path.
  PatrolOutcome process(const FrameView& frame, const Eigen::Isometry3d& W_T_S, const StreamFrameInfo& info);
  // Records a frame refused before it could be read (e.g. a malformed sidecar).
  PatrolOutcome skip(const std::filesystem::path& frame, double stamp, const std::string& reason);
  PatrolOutcome skip(const StreamFrameInfo& info, const std::string& reason);

  [[nodiscard]] const AnomalyDetector& detector() const { return detector_; }
  // The classifier of the templates loaded now (its matchers tell how `score: auto` was resolved).
  [[nodiscard]] const SiteClassifier& classifier() const { return inspector_.classifier(); }

 private:
  void restore_tracks();  // the detector as the map has it (at start, and after a failed commit)
  PatrolOutcome skip_key(const std::string& key, double stamp, const std::string& reason, const std::string& robot);
  // What the map records a frame by, however it came.
  struct FrameRecord {
    std::string key;    // the map's name for it
    std::string shown;  // its name in messages
    double stamp = 0;
    std::string robot;
    std::string truth_object, truth_label;
    std::string attempt;  // the crash-only subject begun for it
  };
  // Inspects the frame and commits it with its observations and alerts (its attempt ends).
  PatrolOutcome inspect_and_record(const FrameView& frame, const Eigen::Isometry3d& W_T_S, const FrameRecord& rec);
  // Reads the reference clouds of the templates (each once per process and file version) when the
  // templates are loaded, not per frame, the attempt counted in the map; one the process died on kMaxAttempts times, or
  // that cannot be read, is refused for the inspector's poses.
  void load_references();
  const Site& site_;
  TemplateStore& store_;
  SemanticMap& map_;
  PatrolConfig config_;
  AnomalyDetector detector_;
  Inspector inspector_;
  bool outbox_;  // the map sends its frames to the fleet: each commit queues its message (docs/fleet.md)
  std::set<std::string> references_seen_;  // attempt subjects (reference version + object) loaded or refused
};

// The key the map knows a frame by: its absolute, lexically normal path.
[[nodiscard]] std::string patrol_frame_key(const std::filesystem::path& frame);

}  // namespace cbostm
