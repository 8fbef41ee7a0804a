# cbostm_node needs roscpp and tf2_ros on top of what the bag component uses (CbostmRos.cmake).
# Found through pkg-config: Debian's catkin CMake configs need catkin_pkg, a Python module Debian 12
# does not ship with them. Defines the imported target PkgConfig::CBOSTM_ROS_NODE when found.
if(CBOSTM_WITH_ROS)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(CBOSTM_ROS_NODE QUIET IMPORTED_TARGET roscpp tf2_ros)
  endif()
  if(CBOSTM_ROS_NODE_FOUND)
    message(STATUS "cbostm: cbostm_node on")
  else()
    message(STATUS "cbostm: roscpp/tf2_ros not found: cbostm_node is not built (tools/install-deps.sh installs them)")
  endif()
endif()
