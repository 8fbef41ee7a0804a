#include "inspection_node.hpp"

#include "area_markers.hpp"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <std_msgs/String.h>
#include <tf2/exceptions.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace cbostm_node {
namespace {

// How the map and the messages name a frame: its topic and its stamp to the nanosecond.
FrameStamp stamp_of(const std::string& topic, const std_msgs::Header& header) {
  char nsec[16];
  std::snprintf(nsec, sizeof nsec, "%09u", header.stamp.nsec);
  return {topic + "@" + std::to_string(header.stamp.sec) + "." + nsec, header.stamp.toSec(),
          std::chrono::steady_clock::now()};
}

std::string default_map_path() {
  const char* ros_home = std::getenv("ROS_HOME");
  const char* home = std::getenv("HOME");
  const std::string dir = ros_home ? std::string(ros_home) : std::string(home ? home : ".") + "/.ros";
  return dir + "/cbostm/map.db";
}

Eigen::Isometry3d isometry_of(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  return T;
}

diagnostic_msgs::DiagnosticArray diagnostics_of(const std::vector<ObjectStatus>& objects, const FrameReport& r,
                                                const std::string& robot, ros::Time stamp) {
  diagnostic_msgs::DiagnosticArray diag;
  diag.header.stamp = stamp;
  for (const ObjectStatus& o : objects) {
    if (std::find(r.seen.begin(), r.seen.end(), o.id) == r.seen.end()) continue;
    diagnostic_msgs::DiagnosticStatus s;
    s.name = "cbostm: " + o.id;
    s.hardware_id = robot;
    s.level = o.alert ? diagnostic_msgs::DiagnosticStatus::ERROR
                      : (o.rejected ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK);
    s.message = o.label + " (" + o.state + ")" + (o.alert ? ", alert open" : "");
    const auto value = [&](const std::string& k, const std::string& v) {
      diagnostic_msgs::KeyValue kv;
      kv.key = k;
      kv.value = v;
      s.values.push_back(kv);
    };
    value("model", o.model);
    value("score", std::to_string(o.score));
    value("runner_up", o.runner_up);
    value("points", std::to_string(o.points));
    value("pose", o.pose_status);
    value("latency_ms", std::to_string(r.latency_ms));
    diag.status.push_back(s);
  }
  return diag;
}

}  // namespace

NodeConfig read_config(const ros::NodeHandle& pnh) {
  NodeConfig c;
  std::string s;
  if (!pnh.getParam("site", s) || s.empty())
    throw std::runtime_error("parameter " + pnh.getNamespace() + "/site is not set: the site file (YAML) is needed");
  c.site = s;
  if (pnh.getParam("templates", s)) c.templates = s;
  c.map = pnh.param<std::string>("map", default_map_path());
  c.world_frame = pnh.param<std::string>("world_frame", c.world_frame);
  c.robot = pnh.param<std::string>("robot", c.robot);
  c.tf_timeout = pnh.param("tf_timeout", c.tf_timeout);
  c.tf_cache = pnh.param("tf_cache", c.tf_cache);
  c.queue_size = std::max(1, pnh.param("queue_size", c.queue_size));
  c.reload_period = pnh.param("reload_period", c.reload_period);
  if (int minutes = 0; pnh.getParam("utc_offset_minutes", minutes)) c.utc_offset_minutes = minutes;
  c.fleet.url = pnh.param<std::string>("publish", "");
  c.fleet.tls_ca = pnh.param<std::string>("tls_ca", "");
  c.fleet.tls_cert = pnh.param<std::string>("tls_cert", "");
  c.fleet.tls_key = pnh.param<std::string>("tls_key", "");
  c.fleet.username = pnh.param<std::string>("username", "");
  c.fleet.password_file = pnh.param<std::string>("password_file", "");
  c.fleet.client_id = pnh.param<std::string>("mqtt_client_id", "");
  c.topic_prefix = pnh.param<std::string>("topic_prefix", "");
  return c;
}

InspectionNode::InspectionNode(ros::NodeHandle nh, ros::NodeHandle pnh, NodeConfig config)
    : core_(std::move(config)), nh_(nh), pnh_(pnh), tf_(ros::Duration(core_.config().tf_cache)), tf_listener_(tf_) {
  const NodeConfig& c = core_.config();
  states_pub_ = pnh_.advertise<std_msgs::String>("states", 10);
  alerts_pub_ = pnh_.advertise<std_msgs::String>("alerts", 10, /*latch=*/true);
  diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, /*latch=*/true);
  // Frames come faster than they are classified: keep the newest few, not a growing backlog.
  cloud_sub_ = nh_.subscribe("points", c.queue_size, &InspectionNode::on_cloud, this);
  depth_sub_ = nh_.subscribe("depth/image", c.queue_size, &InspectionNode::on_depth, this);
  compressed_sub_ = nh_.subscribe("depth/compressed", c.queue_size, &InspectionNode::on_compressed_depth, this);
  info_sub_ = nh_.subscribe("depth/camera_info", 1, &InspectionNode::on_camera_info, this);
  reload_timer_ = nh_.createWallTimer(ros::WallDuration(c.reload_period), &InspectionNode::on_reload_timer, this);
  markers_pub_.publish(area_markers(core_.objects(), core_.world_frame()));
  ROS_INFO("cbostm_node: site %s, %zu objects, %zu templates, map %s, world frame '%s', listening on %s, %s and %s",
           c.site.c_str(), core_.objects().size(), core_.template_count(), c.map.c_str(), core_.world_frame().c_str(),
           cloud_sub_.getTopic().c_str(), depth_sub_.getTopic().c_str(), compressed_sub_.getTopic().c_str());
}

void InspectionNode::on_reload_timer(const ros::WallTimerEvent&) {
  try {
    const std::string what = core_.reload();
    if (!what.empty()) {
      ROS_INFO("cbostm_node: %s", what.c_str());
      markers_pub_.publish(area_markers(core_.objects(), core_.world_frame()));
    }
  } catch (const std::exception& e) {
    // Keep classifying with what was loaded; the new files are reported once per change.
    ROS_ERROR("cbostm_node: keeping the site and templates loaded before: %s", e.what());
  }
}

void InspectionNode::on_camera_info(const sensor_msgs::CameraInfo::ConstPtr& msg) { camera_info_ = msg; }

bool InspectionNode::sensor_pose(const std_msgs::Header& header, Eigen::Isometry3d& W_T_S, std::string& why) {
  try {
    const geometry_msgs::TransformStamped t = tf_.lookupTransform(core_.world_frame(), header.frame_id, header.stamp,
                                                                  ros::Duration(core_.config().tf_timeout));
    W_T_S = isometry_of(t.transform);
    return true;
  } catch (const tf2::TransformException& e) {
    why = "no transform from '" + header.frame_id + "' to '" + core_.world_frame() + "' at " +
          std::to_string(header.stamp.toSec()) + ": " + e.what();
    return false;
  }
}

void InspectionNode::on_cloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  const FrameStamp at = stamp_of(cloud_sub_.getTopic(), msg->header);
  try {
    Eigen::Isometry3d W_T_S;
    std::string why;
    if (!sensor_pose(msg->header, W_T_S, why)) return publish(core_.skip(at, at.key + ": " + why));
    CloudInput in;
    for (const auto& f : msg->fields) in.fields.push_back({f.name, f.offset, f.datatype, f.count});
    in.width = msg->width;
    in.height = msg->height;
    in.point_step = msg->point_step;
    in.row_step = msg->row_step;
    in.big_endian = msg->is_bigendian != 0;
    in.data = msg->data.data();
    in.size = msg->data.size();
    publish(core_.process(in, W_T_S, at));
  } catch (const std::exception& e) {
    // The map could not be written (disk full, a damaged file): nothing of this frame was kept.
    ROS_ERROR_THROTTLE(10, "cbostm_node: %s: not recorded: %s", at.key.c_str(), e.what());
  }
}

cbostm::bag::MessageHeader InspectionNode::header_of(const std_msgs::Header& h) {
  cbostm::bag::MessageHeader out;
  out.frame_id = h.frame_id;
  out.sec = h.stamp.sec;
  out.nsec = h.stamp.nsec;
  return out;
}

void InspectionNode::on_depth(const sensor_msgs::Image::ConstPtr& msg) {
  handle_depth<cbostm::bag::ImageMessage>(msg->header, depth_sub_.getTopic(), [&](cbostm::bag::ImageMessage& m) {
    m.width = msg->width;
    m.height = msg->height;
    m.step = msg->step;
    m.encoding = msg->encoding;
    m.big_endian = msg->is_bigendian != 0;
    m.data = msg->data;
  });
}

void InspectionNode::on_compressed_depth(const sensor_msgs::CompressedImage::ConstPtr& msg) {
  handle_depth<cbostm::bag::CompressedImageMessage>(msg->header, compressed_sub_.getTopic(),
                                                    [&](cbostm::bag::CompressedImageMessage& m) {
                                                      m.format = msg->format;
                                                      m.data = msg->data;
                                                    });
}

template <class Message, class Fill>
void InspectionNode::handle_depth(const std_msgs::Header& header, const std::string& topic, Fill fill) {
  const FrameStamp at = stamp_of(topic, header);
  try {
    Eigen::Isometry3d W_T_S;
    std::string why;
    if (!camera_and_pose(header, at, W_T_S, why)) return publish(core_.skip(at, why));
    DepthInput<Message> in;
    in.image.header = header_of(header);
    fill(in.image);
    in.camera.header = header_of(camera_info_->header);
    in.camera.width = camera_info_->width;
    in.camera.height = camera_info_->height;
    std::copy(camera_info_->K.begin(), camera_info_->K.end(), in.camera.K);
    in.camera_topic = info_sub_.getTopic();
    publish(core_.process(in, W_T_S, at));
  } catch (const std::exception& e) {
    // The map could not be written (disk full, a damaged file): nothing of this frame was kept.
    ROS_ERROR_THROTTLE(10, "cbostm_node: %s: not recorded: %s", at.key.c_str(), e.what());
  }
}

bool InspectionNode::camera_and_pose(const std_msgs::Header& header, const FrameStamp& at, Eigen::Isometry3d& W_T_S,
                                     std::string& why) {
  if (!camera_info_) {
    why = at.key + ": no CameraInfo on " + info_sub_.getTopic() + " yet";
    return false;
  }
  if (sensor_pose(header, W_T_S, why)) return true;
  why = at.key + ": " + why;
  return false;
}

void InspectionNode::publish(const FrameReport& r) {
  if (!r.processed && !r.reason.empty()) ROS_WARN_THROTTLE(5, "cbostm_node: skipped: %s", r.reason.c_str());
  std_msgs::String states;
  states.data = r.states_json;
  states_pub_.publish(states);
  for (const std::string& a : r.alerts) {
    std_msgs::String alert;
    alert.data = a;
    alerts_pub_.publish(alert);
  }
  if (r.seen.empty()) return;
  const std::vector<ObjectStatus> objects = core_.objects();
  diagnostics_pub_.publish(diagnostics_of(objects, r, core_.config().robot, ros::Time::now()));
  markers_pub_.publish(area_markers(objects, core_.world_frame()));
}

}  // namespace cbostm_node
