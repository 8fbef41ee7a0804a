#pragma once
// What cbostm_node does with a frame, apart from ROS: the library's patrol runner on the site, its
// templates and the semantic map, fed frames in ROS's layouts, answering in plain values. Its own
// translation unit because ROS 1's message headers compile only as C++17 and cbostm's as C++20:
// this header needs the standard library and Eigen alone, and builds as either.
#include <cbostm/bag/ros_messages.hpp>
#include <cbostm/fleet/broker.hpp>

#include <Eigen/Geometry>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cbostm_node {

struct NodeConfig {
  std::filesystem::path site;       // ~site
  std::filesystem::path templates;  // ~templates; empty: templates/ beside the site file
  std::filesystem::path map;        // ~map: the semantic map (SQLite)
  std::string world_frame;          // ~world_frame; empty: the site file's world_frame (default map)
  std::string robot;                // ~robot: recorded with each frame
  double tf_timeout = 0.2;          // ~tf_timeout [s]: how long to wait for the sensor's transform
  double tf_cache = 30.0;           // ~tf_cache [s]: how far back transforms are kept
  int queue_size = 2;               // ~queue_size: frames waiting; older ones are dropped
  double reload_period = 2.0;       // ~reload_period [s]: how often the site and templates are re-read
  std::optional<int> utc_offset_minutes;  // ~utc_offset_minutes, for `during` windows; unset: TZ
  // ~publish (the broker's url; empty: none), ~tls_ca, ~tls_cert, ~tls_key, ~username,
  // ~password_file, ~mqtt_client_id: the map's frames also go to the fleet (docs/fleet.md).
  cbostm::BrokerOptions fleet;
  std::string topic_prefix;  // ~topic_prefix; empty: cbostm/v1/<the site file's name>
};

// A sensor_msgs/PointCloud2's fields and bytes, not owned.
struct CloudInput {
  struct Field {
    std::string name;
    std::uint32_t offset = 0;
    std::uint8_t datatype = 0;  // sensor_msgs/PointField: 7 float32, 8 float64
    std::uint32_t count = 0;
  };
  std::vector<Field> fields;
  std::uint32_t width = 0, height = 0, point_step = 0, row_step = 0;
  bool big_endian = false;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

// A depth image (sensor_msgs/Image, or CompressedImage compressedDepth) and the CameraInfo it is
// seen with, as the library's plain message structs (cbostm/bag/ros_messages.hpp), the ones the
// bag reader decodes: a live topic and a recorded bag go through the same code.
template <class Message>
struct DepthInput {
  Message image;
  cbostm::bag::CameraInfoMessage camera;
  std::string camera_topic;
};

// When and where a frame was taken, and when it came in.
struct FrameStamp {
  std::string key;  // topic@sec.nsec: the map's and the messages' name for it
  double stamp = 0;
  std::chrono::steady_clock::time_point received;
};

// One object of the site as the markers and diagnostics show it.
struct ObjectStatus {
  std::string id, model;
  Eigen::Isometry3d W_T_A = Eigen::Isometry3d::Identity();  // the area's box in the world
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  bool seen = false;  // since the node started
  std::string label, state, runner_up, pose_status;
  double score = 0, runner_up_score = 0;
  std::size_t points = 0;
  bool rejected = false;
  bool alert = false;  // an alert of the object is open
};

// The answer for one frame.
struct FrameReport {
  bool processed = false;            // else skipped (or already in the map), with `reason`
  std::string reason;
  std::string states_json;           // what ~states publishes
  std::vector<std::string> alerts;   // each alert raised or cleared, as JSON
  std::vector<std::string> seen;     // ids of the objects in view
  double latency_ms = 0;             // from FrameStamp::received to the answer
};

class NodeCore {
 public:
  // Loads the site and the templates and opens the map; throws cbostm::Error when it cannot.
  explicit NodeCore(NodeConfig config);
  ~NodeCore();
  NodeCore(const NodeCore&) = delete;
  NodeCore& operator=(const NodeCore&) = delete;

  [[nodiscard]] const NodeConfig& config() const;
  [[nodiscard]] const std::string& world_frame() const;  // the config's, else the site file's
  [[nodiscard]] std::size_t template_count() const;
  [[nodiscard]] std::vector<ObjectStatus> objects() const;  // every object of the site

  // Classify one frame seen from W_T_S and record it. Never throws for a bad message: it is
  // skipped with its reason. Throws cbostm::Error only when the map cannot be written.
  FrameReport process(const CloudInput& cloud, const Eigen::Isometry3d& W_T_S, const FrameStamp& at);
  FrameReport process(const DepthInput<cbostm::bag::ImageMessage>& depth, const Eigen::Isometry3d& W_T_S,
                      const FrameStamp& at);
  FrameReport process(const DepthInput<cbostm::bag::CompressedImageMessage>& depth, const Eigen::Isometry3d& W_T_S,
                      const FrameStamp& at);
  // A frame refused before it could be classified (e.g. TF cannot place it).
  FrameReport skip(const FrameStamp& at, const std::string& reason);

  // Re-reads the site file if it changed, else the templates if they did. Returns what changed
  // (empty: nothing); throws cbostm::Error with what is wrong with the new files, keeping the old.
  std::string reload();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace cbostm_node
