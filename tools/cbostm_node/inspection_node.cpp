#include "inspection_node.hpp"

#include "ros_frames.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/inspector.hpp>
#include <cbostm/map/map_export.hpp>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <fmt/core.h>

#include <algorithm>
#include <cstdlib>
#include <system_error>

namespace cbostm_node {
namespace {

std::filesystem::file_time_type mtime_of(const std::filesystem::path& p) {
  std::error_code ec;
  const auto t = std::filesystem::last_write_time(p, ec);
  return ec ? std::filesystem::file_time_type::min() : t;
}

// How the map and the messages name a frame: its topic and its stamp to the nanosecond.
std::string frame_key(const std::string& topic, const ros::Time& stamp) {
  return fmt::format("{}@{}.{:09}", topic, stamp.sec, stamp.nsec);
}

std::filesystem::path default_map_path() {
  const char* ros_home = std::getenv("ROS_HOME");
  const char* home = std::getenv("HOME");
  const std::filesystem::path dir = ros_home ? std::filesystem::path(ros_home)
                                             : std::filesystem::path(home ? home : ".") / ".ros";
  return dir / "cbostm" / "map.db";
}

}  // namespace

NodeConfig read_config(const ros::NodeHandle& pnh) {
  NodeConfig c;
  std::string s;
  if (!pnh.getParam("site", s) || s.empty())
    throw cbostm::Error(fmt::format("parameter {}/site is not set: the site file (YAML) is needed", pnh.getNamespace()));
  c.site = s;
  if (pnh.getParam("templates", s)) c.templates = s;
  c.map = pnh.param<std::string>("map", default_map_path().string());
  c.world_frame = pnh.param<std::string>("world_frame", c.world_frame);
  c.robot = pnh.param<std::string>("robot", c.robot);
  c.tf_timeout = pnh.param("tf_timeout", c.tf_timeout);
  c.tf_cache = pnh.param("tf_cache", c.tf_cache);
  c.queue_size = std::max(1, pnh.param("queue_size", c.queue_size));
  c.reload_period = pnh.param("reload_period", c.reload_period);
  if (int minutes = 0; pnh.getParam("utc_offset_minutes", minutes)) c.utc_offset_minutes = minutes;
  return c;
}

InspectionNode::InspectionNode(ros::NodeHandle nh, ros::NodeHandle pnh, NodeConfig config)
    : config_(std::move(config)), nh_(nh), pnh_(pnh), tf_(ros::Duration(config_.tf_cache)), tf_listener_(tf_),
      map_([&] {
        std::filesystem::create_directories(config_.map.parent_path().empty() ? "." : config_.map.parent_path());
        return config_.map;
      }()),
      pipeline_(load_pipeline()) {
  states_pub_ = pnh_.advertise<std_msgs::String>("states", 10);
  alerts_pub_ = pnh_.advertise<std_msgs::String>("alerts", 10, /*latch=*/true);
  diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, /*latch=*/true);
  // Frames come faster than they are classified: keep the newest few, not a growing backlog.
  cloud_sub_ = nh_.subscribe("points", config_.queue_size, &InspectionNode::on_cloud, this);
  depth_sub_ = nh_.subscribe("depth/image", config_.queue_size, &InspectionNode::on_depth, this);
  info_sub_ = nh_.subscribe("depth/camera_info", 1, &InspectionNode::on_camera_info, this);
  reload_timer_ = nh_.createWallTimer(ros::WallDuration(config_.reload_period), &InspectionNode::on_reload_timer, this);
  markers_pub_.publish(area_markers(pipeline_->site, looks_, config_.world_frame));
  ROS_INFO("cbostm_node: site %s, %zu objects, %zu templates, map %s, world frame '%s'", config_.site.c_str(),
           pipeline_->site.objects.size(), pipeline_->runner->classifier().template_count(), config_.map.c_str(),
           config_.world_frame.c_str());
}

std::unique_ptr<InspectionNode::Pipeline> InspectionNode::load_pipeline() {
  auto p = std::make_unique<Pipeline>();
  p->site_mtime = mtime_of(config_.site);
  p->site = cbostm::load_site(config_.site);
  const std::filesystem::path dir =
      config_.templates.empty() ? config_.site.parent_path() / "templates" : config_.templates;
  p->store = std::make_unique<cbostm::TemplateStore>(dir, cbostm::TemplateStore::OnBadFile::skip);
  for (const auto& problem : p->store->problems()) ROS_WARN("cbostm_node: template refused: %s", problem.c_str());
  cbostm::PatrolConfig pc;
  pc.default_robot = config_.robot;
  pc.clock.utc_offset_minutes = config_.utc_offset_minutes;
  p->runner = std::make_unique<cbostm::PatrolRunner>(p->site, *p->store, map_, pc);
  return p;
}

void InspectionNode::on_reload_timer(const ros::WallTimerEvent&) {
  try {
    if (mtime_of(config_.site) != pipeline_->site_mtime) {
      auto next = load_pipeline();
      pipeline_ = std::move(next);
      ROS_INFO("cbostm_node: site file %s re-read: %zu objects", config_.site.c_str(), pipeline_->site.objects.size());
      markers_pub_.publish(area_markers(pipeline_->site, looks_, config_.world_frame));
    } else if (pipeline_->runner->refresh_templates()) {
      ROS_INFO("cbostm_node: templates re-read: %zu", pipeline_->runner->classifier().template_count());
    }
  } catch (const std::exception& e) {
    // Keep classifying with what was loaded; say once per change what is wrong with the new files.
    pipeline_->site_mtime = mtime_of(config_.site);
    ROS_ERROR("cbostm_node: keeping the site and templates loaded before: %s", e.what());
  }
}

void InspectionNode::on_camera_info(const sensor_msgs::CameraInfo::ConstPtr& msg) { camera_info_ = msg; }

void InspectionNode::on_cloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  const ros::WallTime received = ros::WallTime::now();
  handle(msg->header, cloud_sub_.getTopic(), received,
         [&](cbostm::Frame& scratch, const std::string& source) { return view_of_cloud(*msg, scratch, source); });
}

void InspectionNode::on_depth(const sensor_msgs::Image::ConstPtr& msg) {
  const ros::WallTime received = ros::WallTime::now();
  handle(msg->header, depth_sub_.getTopic(), received, [&](cbostm::Frame& scratch, const std::string& source) {
    if (!camera_info_)
      throw cbostm::Error(fmt::format("{}: no CameraInfo on {} yet", source, info_sub_.getTopic()));
    scratch = frame_of_depth_image(*msg, *camera_info_, source);
    return cbostm::FrameView(scratch);
  });
}

template <class MakeView>
void InspectionNode::handle(const std_msgs::Header& header, const std::string& topic, ros::WallTime received,
                            MakeView make_view) {
  const std::string key = frame_key(topic, header.stamp);
  const cbostm::StreamFrameInfo info{key, header.stamp.toSec(), config_.robot};
  cbostm::PatrolRunner& runner = *pipeline_->runner;
  cbostm::PatrolOutcome out;
  try {
    try {
      cbostm::Frame scratch;
      const cbostm::FrameView view = make_view(scratch, key);
      const geometry_msgs::TransformStamped W_T_S = tf_.lookupTransform(
          config_.world_frame, header.frame_id, header.stamp, ros::Duration(config_.tf_timeout));
      out = runner.process(view, isometry_of(W_T_S.transform), info);
    } catch (const tf2::TransformException& e) {
      out = runner.skip(info, fmt::format("{}: no transform from '{}' to '{}' at {}: {}", key, header.frame_id,
                                          config_.world_frame, header.stamp.toSec(), e.what()));
    } catch (const cbostm::Error& e) {
      out = runner.skip(info, e.what());
    }
  } catch (const std::exception& e) {
    // The map could not be written (disk full, a damaged file): nothing of this frame was kept.
    ROS_ERROR_THROTTLE(10, "cbostm_node: %s: not recorded: %s", key.c_str(), e.what());
    return;
  }
  if (out.status == cbostm::PatrolOutcome::Status::skipped)
    ROS_WARN_THROTTLE(5, "cbostm_node: skipped: %s", out.reason.c_str());
  for (const std::string& why : out.no_pose) ROS_DEBUG("cbostm_node: %s: %s", key.c_str(), why.c_str());
  publish(key, info.stamp, out, (ros::WallTime::now() - received).toSec() * 1e3);
}

void InspectionNode::publish(const std::string& source, double stamp, const cbostm::PatrolOutcome& out,
                             double latency_ms) {
  const cbostm::Site& site = pipeline_->site;
  std_msgs::String states;
  states.data = cbostm::frame_answer_json(
      {source, stamp, cbostm::to_string(out.status), out.reason, latency_ms, out.objects});
  states_pub_.publish(states);

  for (const cbostm::AlertEvent& e : out.events) {
    std_msgs::String alert;
    const cbostm::ObjectSpec* spec = site.find_object(e.object_id);
    alert.data = cbostm::alert_event_json(e, spec ? spec->model : std::string(), source);
    alerts_pub_.publish(alert);
  }
  if (out.objects.empty()) return;

  diagnostic_msgs::DiagnosticArray diag;
  diag.header.stamp = ros::Time(stamp);
  for (const cbostm::ObjectInspection& o : out.objects) {
    const cbostm::ObjectTrack track = pipeline_->runner->detector().track(o.object_id());
    bool alert = false;
    for (const auto& k : track.kinds) alert = alert || k.open;
    looks_[o.object_id()] = ObjectLook{o.label, o.match.rejected, alert};
    diagnostic_msgs::DiagnosticStatus s;
    s.name = "cbostm: " + o.object_id();
    s.hardware_id = config_.robot;
    s.level = alert ? diagnostic_msgs::DiagnosticStatus::ERROR
                    : (o.match.rejected ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK);
    s.message = fmt::format("{} ({}){}", o.label, o.state, alert ? ", alert open" : "");
    const auto value = [&](std::string k, std::string v) {
      diagnostic_msgs::KeyValue kv;
      kv.key = std::move(k);
      kv.value = std::move(v);
      s.values.push_back(std::move(kv));
    };
    value("model", o.match.model);
    value("score", fmt::format("{:.3f}", o.match.score));
    value("runner_up", o.match.runner_up);
    value("points", std::to_string(o.match.points));
    value("pose", to_string(o.pose_status));
    value("latency_ms", fmt::format("{:.1f}", latency_ms));
    diag.status.push_back(std::move(s));
  }
  diagnostics_pub_.publish(diag);
  markers_pub_.publish(area_markers(site, looks_, config_.world_frame));
}

}  // namespace cbostm_node
