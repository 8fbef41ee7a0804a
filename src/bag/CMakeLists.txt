# Frames out of ROS 1 bags (docs/file-formats.md). The decoders (PointCloud2, depth Image) are ours
# and always built; reading the bag and its TF goes through Debian's rosbag_storage and tf2, in
# ros_bag_file.cpp alone, when CBOSTM_WITH_ROS is on; without it the component says so when asked
# to open a bag.
cbostm_add_component(bag
  SOURCES bag_reader.cpp bag_record_check.cpp bag_message_name.cpp point_cloud2.cpp depth_image_message.cpp
          compressed_depth.cpp serialized_lengths.cpp
  PUBLIC cbostm::io
  PRIVATE fmt::fmt)
if(CBOSTM_WITH_ROS)
  target_sources(cbostm_bag PRIVATE ros_bag_file.cpp serialized_messages.cpp)
  # ROS 1's generated message headers use std::allocator<void>::rebind, gone in C++20: these two
  # files are C++17 (the flag comes after the target's -std=c++20, so it wins).
  set_source_files_properties(ros_bag_file.cpp serialized_messages.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
  target_link_libraries(cbostm_bag PRIVATE cbostm_ros_bag)
else()
  target_sources(cbostm_bag PRIVATE ros_bag_unavailable.cpp)
endif()
