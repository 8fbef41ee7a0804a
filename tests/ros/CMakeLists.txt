# cbostm_node against a real rosmaster, roslaunch and rosbag play (all on 127.0.0.1, bounded in time).
find_program(CBOSTM_ROSMASTER rosmaster)
find_program(CBOSTM_ROSLAUNCH roslaunch)
find_program(CBOSTM_ROSBAG rosbag)
if(NOT (TARGET cbostm_node AND TARGET cbostm_ros_bag AND CBOSTM_ROSMASTER AND CBOSTM_ROSLAUNCH AND CBOSTM_ROSBAG))
  message(STATUS "cbostm: the ROS node test is not built (needs cbostm_node, rosbag_storage, rosmaster, roslaunch, rosbag)")
  return()
endif()
cbostm_add_test(test_ros_node test_node.cpp ros_harness.cpp)
# ros_harness.cpp includes ROS 1's headers, which compile only as C++17; the test sees it through
# ros_harness.hpp (std and Eigen only).
set_source_files_properties(ros_harness.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
target_include_directories(test_ros_node PRIVATE ${PROJECT_SOURCE_DIR}/tests/map)
target_link_libraries(test_ros_node PRIVATE PkgConfig::CBOSTM_ROS_NODE cbostm_ros_bag SQLite::SQLite3)
target_compile_definitions(test_ros_node PRIVATE CBOSTM_NODE_DIR="$<TARGET_FILE_DIR:cbostm_node>")
add_dependencies(test_ros_node cboscan cbostm_node)
# ~publish: the node sends its map to `cboscan fleet serve` through a real Mosquitto on 127.0.0.1,
# with tests/fleet's broker and row helpers.
if(CBOSTM_WITH_MQTT AND CBOSTM_MOSQUITTO_BROKER)
  target_sources(test_ros_node PRIVATE ${PROJECT_SOURCE_DIR}/tests/fleet/mosquitto_broker.cpp)
  target_include_directories(test_ros_node PRIVATE ${PROJECT_SOURCE_DIR}/tests/fleet)
  target_compile_definitions(test_ros_node PRIVATE CBOSTM_MOSQUITTO_BROKER="${CBOSTM_MOSQUITTO_BROKER}")
endif()
