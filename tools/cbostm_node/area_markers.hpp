#pragma once
// The site's areas for RViz: one box per object, coloured by what the robot last saw there, and
// its label above it.
#include <cbostm/map/anomaly.hpp>
#include <cbostm/match/site.hpp>

#include <visualization_msgs/MarkerArray.h>

#include <map>
#include <string>

namespace cbostm_node {

// What the markers show of one object.
struct ObjectLook {
  std::string label;      // empty: not seen since the node started
  bool rejected = false;  // none of the templates matched well
  bool alert = false;     // an alert of the object is open
};

// Green: seen and in order; red: an alert is open; amber: no template matched; grey: not seen yet.
[[nodiscard]] visualization_msgs::MarkerArray area_markers(const cbostm::Site& site,
                                                           const std::map<std::string, ObjectLook>& looks,
                                                           const std::string& world_frame);

}  // namespace cbostm_node
