#include "area_markers.hpp"

#include <Eigen/Geometry>

namespace cbostm_node {
namespace {

std_msgs::ColorRGBA colour(const ObjectStatus& look) {
  std_msgs::ColorRGBA c;
  c.a = 0.45f;
  if (!look.seen) c.r = c.g = c.b = 0.6f;
  else if (look.alert) c.r = 0.9f, c.g = 0.1f, c.b = 0.1f;
  else if (look.rejected) c.r = 1.0f, c.g = 0.65f, c.b = 0.0f;
  else c.r = 0.1f, c.g = 0.8f, c.b = 0.2f;
  return c;
}

geometry_msgs::Pose pose_of(const Eigen::Isometry3d& T) {
  geometry_msgs::Pose p;
  p.position.x = T.translation().x();
  p.position.y = T.translation().y();
  p.position.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  p.orientation.w = q.w();
  p.orientation.x = q.x();
  p.orientation.y = q.y();
  p.orientation.z = q.z();
  return p;
}

}  // namespace

visualization_msgs::MarkerArray area_markers(const std::vector<ObjectStatus>& objects, const std::string& world_frame) {
  visualization_msgs::MarkerArray out;
  int id = 0;
  for (const ObjectStatus& look : objects) {
    const Eigen::Isometry3d& W_T_A = look.W_T_A;

    visualization_msgs::Marker box;
    box.header.frame_id = world_frame;
    box.ns = "cbostm_areas";
    box.id = id++;
    box.type = visualization_msgs::Marker::CUBE;
    box.action = visualization_msgs::Marker::ADD;
    box.pose = pose_of(W_T_A);
    box.scale.x = look.size.x();
    box.scale.y = look.size.y();
    box.scale.z = look.size.z();
    box.color = colour(look);
    out.markers.push_back(box);

    visualization_msgs::Marker text = box;
    text.ns = "cbostm_labels";
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.pose.position.z += look.size.z() / 2 + 0.15;
    text.scale.x = text.scale.y = 0;
    text.scale.z = 0.15;  // letter height [m]
    text.color.r = text.color.g = text.color.b = text.color.a = 1.0f;
    text.text = look.id + ": " + (look.seen ? look.label : "not seen") + (look.alert ? " (alert)" : "");
    out.markers.push_back(text);
  }
  return out;
}

}  // namespace cbostm_node
