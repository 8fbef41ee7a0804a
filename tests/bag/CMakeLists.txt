# Tests of rosbag input (src/bag). Bags are written with rosbag_storage's own writer
# (bag_writer.cpp, C++17 as src/bag/ros_bag_file.cpp is); without ROS the suite checks that the
# library says so.
if(CBOSTM_WITH_ROS)
  cbostm_add_test(test_bag bag_writer.cpp bag_test_util.cpp test_bag_read.cpp test_bag_external.cpp)
  set_source_files_properties(bag_writer.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
  target_link_libraries(test_bag PRIVATE cbostm_ros_bag GTest::gmock)
else()
  cbostm_add_test(test_bag test_bag_unavailable.cpp)
endif()
