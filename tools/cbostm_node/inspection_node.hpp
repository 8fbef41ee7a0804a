#pragma once
// cbostm_node: classifies every object of the site in each depth frame a ROS topic brings, with the
// sensor's pose from TF, through the library's patrol runner (so its answers and its semantic map
// are those of `cboscan patrol`), and publishes what it saw. Thin on purpose: messages in, the
// library's one call, messages out. Topics and parameters: docs/ros.md.
#include "area_markers.hpp"

#include <cbostm/map/patrol_runner.hpp>
#include <cbostm/map/semantic_map.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

namespace cbostm_node {

struct NodeConfig {
  std::filesystem::path site;       // ~site
  std::filesystem::path templates;  // ~templates; empty: templates/ beside the site file
  std::filesystem::path map;        // ~map: the semantic map (SQLite)
  std::string world_frame = "map";  // ~world_frame: the site's frame in TF
  std::string robot;                // ~robot: recorded with each frame
  double tf_timeout = 0.2;          // ~tf_timeout [s]: how long to wait for the sensor's transform
  double tf_cache = 30.0;           // ~tf_cache [s]: how far back transforms are kept
  int queue_size = 2;               // ~queue_size: frames waiting; older ones are dropped
  double reload_period = 2.0;       // ~reload_period [s]: how often the site and templates are re-read
  std::optional<int> utc_offset_minutes;  // ~utc_offset_minutes, for `during` windows; unset: TZ
};

// Reads ~site, ~templates, ... from the private node handle. Throws cbostm::Error without ~site.
[[nodiscard]] NodeConfig read_config(const ros::NodeHandle& pnh);

class InspectionNode {
 public:
  // Loads the site and templates and opens the map; throws cbostm::Error when it cannot.
  InspectionNode(ros::NodeHandle nh, ros::NodeHandle pnh, NodeConfig config);

 private:
  // The site, its templates and the runner: replaced together when the site file changes.
  struct Pipeline {
    cbostm::Site site;
    std::filesystem::file_time_type site_mtime;
    std::unique_ptr<cbostm::TemplateStore> store;
    std::unique_ptr<cbostm::PatrolRunner> runner;
  };
  [[nodiscard]] std::unique_ptr<Pipeline> load_pipeline();

  void on_cloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void on_depth(const sensor_msgs::Image::ConstPtr& msg);
  void on_camera_info(const sensor_msgs::CameraInfo::ConstPtr& msg);
  void on_reload_timer(const ros::WallTimerEvent&);

  // Registers, classifies, records and publishes one frame; never throws for a bad message.
  template <class MakeView>
  void handle(const std_msgs::Header& header, const std::string& topic, ros::WallTime received, MakeView make_view);
  void publish(const std::string& source, double stamp, const cbostm::PatrolOutcome& out, double latency_ms);

  NodeConfig config_;
  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  cbostm::SemanticMap map_;
  std::unique_ptr<Pipeline> pipeline_;
  sensor_msgs::CameraInfo::ConstPtr camera_info_;
  std::map<std::string, ObjectLook> looks_;
  ros::Subscriber cloud_sub_, depth_sub_, info_sub_;
  ros::Publisher states_pub_, alerts_pub_, diagnostics_pub_, markers_pub_;
  ros::WallTimer reload_timer_;
};

}  // namespace cbostm_node
