# cbostm_node: the ROS 1 node, a thin layer of messages over the library (docs/ros.md).
add_executable(cbostm_node main.cpp inspection_node.cpp area_markers.cpp node_core.cpp)
# ROS 1's message headers do not compile as C++20 (std::allocator<void>::rebind) and cbostm's need
# it: the files that include ROS are C++17 and see the library only through node_core.hpp.
set_source_files_properties(main.cpp inspection_node.cpp area_markers.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
target_link_libraries(cbostm_node PRIVATE cbostm::inspect cbostm::map cbostm::bag cbostm::fleet fmt::fmt PkgConfig::CBOSTM_ROS_NODE)
# ROS's headers are not ours to keep warning-free.
get_target_property(ros_includes PkgConfig::CBOSTM_ROS_NODE INTERFACE_INCLUDE_DIRECTORIES)
if(ros_includes)
  target_include_directories(cbostm_node SYSTEM PRIVATE ${ros_includes})
endif()
cbostm_target_options(cbostm_node)
# The build folder is a ROS package too (package.xml beside the binary): roslaunch finds the node
# there with ROS_PACKAGE_PATH=<build>/tools/cbostm_node, as the integration test does.
configure_file(package.xml ${CMAKE_CURRENT_BINARY_DIR}/package.xml COPYONLY)
configure_file(cbostm.launch ${CMAKE_CURRENT_BINARY_DIR}/cbostm.launch COPYONLY)
# Installed as a ROS package folder, share/cbostm/ with the node beside package.xml and the launch
# file: roslaunch and rosrun find it with ROS_PACKAGE_PATH=<prefix>/share (catkin's lib/<package>/
# would need a catkin workspace marker in the prefix).
set_target_properties(cbostm_node PROPERTIES INSTALL_RPATH "$ORIGIN/../../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS cbostm_node RUNTIME DESTINATION ${CMAKE_INSTALL_DATADIR}/cbostm)
install(FILES package.xml cbostm.launch DESTINATION ${CMAKE_INSTALL_DATADIR}/cbostm)
