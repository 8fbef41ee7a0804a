add_subdirectory(cboscan)
if(CBOSTM_ROS_NODE_FOUND)
  add_subdirectory(cbostm_node)
endif()
