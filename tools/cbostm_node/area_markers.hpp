#pragma once
// The site's areas for RViz: one box per object, coloured by what the robot last saw there, and
// its label above it.
#include "node_core.hpp"

#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <vector>

namespace cbostm_node {

// Green: seen and in order; red: an alert is open; amber: no template matched; grey: not seen yet.
[[nodiscard]] visualization_msgs::MarkerArray area_markers(const std::vector<ObjectStatus>& objects,
                                                           const std::string& world_frame);

}  // namespace cbostm_node
