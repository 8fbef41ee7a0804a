# Tests of rosbag input (src/bag). Bags are written with rosbag_storage's own writer
# (bag_writer.cpp, C++17 as src/bag/ros_bag_file.cpp is); without ROS the suite checks that the
# library says so.
if(CBOSTM_WITH_ROS)
  cbostm_add_test(test_bag bag_writer.cpp bag_test_util.cpp test_bag_read.cpp test_bag_external.cpp test_bag_cli.cpp
                  test_bag_record_check.cpp test_cloud_to_frame.cpp)
  add_dependencies(test_bag cboscan)
  set_source_files_properties(bag_writer.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
  target_link_libraries(test_bag PRIVATE cbostm_ros_bag GTest::gmock)
  # Writes tests/fuzz/corpus/bag (fuzz_bag's seeds): make_bag_seeds tests/fuzz/corpus/bag
  add_executable(make_bag_seeds make_bag_seeds.cpp bag_writer.cpp bag_test_util.cpp)
  target_link_libraries(make_bag_seeds PRIVATE cbostm_test_support cbostm_ros_bag)
  cbostm_target_options(make_bag_seeds)
else()
  cbostm_add_test(test_bag test_bag_unavailable.cpp)
endif()
