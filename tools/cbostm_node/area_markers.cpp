#include "area_markers.hpp"

#include <Eigen/Geometry>

namespace cbostm_node {
namespace {

std_msgs::ColorRGBA colour(const ObjectLook& look) {
  std_msgs::ColorRGBA c;
  c.a = 0.45f;
  if (look.label.empty()) c.r = c.g = c.b = 0.6f;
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

visualization_msgs::MarkerArray area_markers(const cbostm::Site& site, const std::map<std::string, ObjectLook>& looks,
                                             const std::string& world_frame) {
  visualization_msgs::MarkerArray out;
  int id = 0;
  for (const cbostm::ObjectSpec& o : site.objects) {
    const auto it = looks.find(o.id);
    const ObjectLook look = it == looks.end() ? ObjectLook{} : it->second;
    const Eigen::Isometry3d W_T_A = o.area.W_T_A();

    visualization_msgs::Marker box;
    box.header.frame_id = world_frame;
    box.ns = "cbostm_areas";
    box.id = id++;
    box.type = visualization_msgs::Marker::CUBE;
    box.action = visualization_msgs::Marker::ADD;
    box.pose = pose_of(W_T_A);
    box.scale.x = o.area.size.x();
    box.scale.y = o.area.size.y();
    box.scale.z = o.area.size.z();
    box.color = colour(look);
    out.markers.push_back(box);

    visualization_msgs::Marker text = box;
    text.ns = "cbostm_labels";
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.pose.position.z += o.area.size.z() / 2 + 0.15;
    text.scale.x = text.scale.y = 0;
    text.scale.z = 0.15;  // letter height [m]
    text.color.r = text.color.g = text.color.b = text.color.a = 1.0f;
    text.text = o.id + ": " + (look.label.empty() ? "not seen" : look.label) + (look.alert ? " (alert)" : "");
    out.markers.push_back(text);
  }
  return out;
}

}  // namespace cbostm_node
