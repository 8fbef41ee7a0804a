add_subdirectory(cboscan)
if(TARGET PkgConfig::CBOSTM_ROS_NODE)
  add_subdirectory(cbostm_node)
endif()
