<?xml version="1.0"?>
<!-- So that roslaunch and rosrun find cbostm_node (ROS_PACKAGE_PATH=<prefix>/share): docs/ros.md. -->
<package format="2">
  <name>cbostm</name>
  <version>0.1.0</version>
  <description>Spatial template matching of doors, windows and fire extinguishers in depth frames</description>
  <maintainer email="cbostm@example.org">cbostm developers</maintainer>
  <license>BSD-3-Clause</license>
  <depend>roscpp</depend>
  <depend>tf2_ros</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>visualization_msgs</depend>
</package>
