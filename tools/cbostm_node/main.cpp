// cbostm_node: the ROS 1 node. Parameters, topics and a launch file: docs/ros.md.
#include "inspection_node.hpp"

#include <ros/ros.h>

#include <exception>

int main(int argc, char** argv) {
  ros::init(argc, argv, "cbostm");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    cbostm_node::InspectionNode node(nh, pnh, cbostm_node::read_config(pnh));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("cbostm_node: %s", e.what());
    return 1;
  }
  return 0;
}
