# ROS 1 as Debian 12 packages it (librosbag-storage-dev, libsensor-msgs-dev, libtf2-dev,
# libtf2-msgs-dev): rosbag reading and TF for the `bag` component. Found by its headers and
# libraries, not by its catkin CMake configs: those pull in Debian's ament-built pluginlib, whose
# config needs Python's ament_package. Defines the target cbostm_ros_bag (include directories as
# SYSTEM, libraries) and CBOSTM_WITH_ROS, ON by default when everything is there.
set(_ros_headers rosbag/bag.h rosbag/view.h tf2/buffer_core.h sensor_msgs/PointCloud2.h sensor_msgs/Image.h
    sensor_msgs/CameraInfo.h sensor_msgs/CompressedImage.h tf2_msgs/TFMessage.h)
set(_ros_libraries rosbag_storage roscpp_serialization rostime cpp_common console_bridge boost_filesystem tf2)
# rosbag/bag.h includes pluginlib, which Debian installs ROS 2 style, one folder per package.
set(_ros_subdir_headers pluginlib:pluginlib/class_loader.hpp class_loader:class_loader/class_loader.hpp
    rcpputils:rcpputils/shared_library.hpp rcutils:rcutils/types.h
    ament_index_cpp:ament_index_cpp/get_package_prefix.hpp)

set(_ros_missing "")
set(_ros_include_dirs "")
foreach(h ${_ros_headers})
  string(MAKE_C_IDENTIFIER "CBOSTM_ROS_H_${h}" var)
  find_path(${var} ${h})
  if(NOT ${var})
    list(APPEND _ros_missing ${h})
  endif()
  mark_as_advanced(${var})
endforeach()
foreach(entry ${_ros_subdir_headers})
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 subdir)
  list(GET entry 1 h)
  string(MAKE_C_IDENTIFIER "CBOSTM_ROS_H_${h}" var)
  find_path(${var} ${h} PATH_SUFFIXES ${subdir})
  if(${var})
    list(APPEND _ros_include_dirs ${${var}})
  else()
    list(APPEND _ros_missing ${h})
  endif()
  mark_as_advanced(${var})
endforeach()
set(_ros_library_files "")
foreach(l ${_ros_libraries})
  find_library(CBOSTM_ROS_LIB_${l} ${l})
  if(CBOSTM_ROS_LIB_${l})
    list(APPEND _ros_library_files ${CBOSTM_ROS_LIB_${l}})
  else()
    list(APPEND _ros_missing lib${l})
  endif()
  mark_as_advanced(CBOSTM_ROS_LIB_${l})
endforeach()

if(_ros_missing)
  set(_ros_found OFF)
else()
  set(_ros_found ON)
endif()
option(CBOSTM_WITH_ROS "Build rosbag input (src/bag) against Debian's ROS 1 packages (default: ON when found)" ${_ros_found})
if(CBOSTM_WITH_ROS AND _ros_missing)
  message(FATAL_ERROR "CBOSTM_WITH_ROS is ON but these are missing: ${_ros_missing}. "
                      "Run tools/install-deps.sh, or configure with -DCBOSTM_WITH_ROS=OFF (docs/building.md).")
endif()
if(CBOSTM_WITH_ROS)
  list(REMOVE_DUPLICATES _ros_include_dirs)
  # Imported, so that the install export does not need it (it is a private dependency).
  add_library(cbostm_ros_bag INTERFACE IMPORTED GLOBAL)
  set_target_properties(cbostm_ros_bag PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_ros_include_dirs}"
                        INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_ros_include_dirs}"
                        INTERFACE_LINK_LIBRARIES "${_ros_library_files}")
  message(STATUS "cbostm: rosbag input on (CBOSTM_WITH_ROS)")
elseif(_ros_missing)
  message(STATUS "cbostm: rosbag input off (ROS 1 packages not found: ${_ros_missing})")
else()
  message(STATUS "cbostm: rosbag input off (CBOSTM_WITH_ROS=OFF)")
endif()
