# The peers cbostm is compared with (docs/peers.md). ESF + nearest neighbour needs PCL's features
# module, always there; PointNet needs libtorch and is built with -DCBOSTM_POINTNET=ON when it is found.
find_package(PCL 1.10 REQUIRED COMPONENTS features)
cbostm_add_component(peers
  SOURCES esf.cpp compare.cpp compare_report.cpp pointnet_input.cpp
  PUBLIC cbostm::eval
  PRIVATE cbostm::io fmt::fmt)
cbostm_link_pcl(cbostm_peers)
target_link_libraries(cbostm_peers PRIVATE ${PCL_FEATURES_LIBRARIES})

# Off by default: linking libtorch (and the ~300 libraries it pulls in, OpenCV among them) into
# libcbostm_peers adds ~0.6 s of CPU to the start of every program that uses it, cboscan included.
option(CBOSTM_POINTNET "Build the PointNet peer with libtorch (Debian: libtorch-dev) into libcbostm_peers" OFF)
# libtorch's imported targets name each other in generator expressions that are evaluated where
# cbostm_peers is defined (src/peers/), so they must be global: find_package(... GLOBAL) needs CMake 3.24.
if(CBOSTM_POINTNET AND CMAKE_VERSION VERSION_GREATER_EQUAL 3.24)
  find_package(Torch QUIET GLOBAL)
endif()
if(CBOSTM_POINTNET AND Torch_FOUND)
  message(STATUS "cbostm: PointNet peer with libtorch ${Torch_VERSION}")
  target_sources(cbostm_peers PRIVATE pointnet_torch.cpp)
  # libtorch only in this one file: its headers as system headers, its flags on it alone.
  set_source_files_properties(pointnet_torch.cpp PROPERTIES COMPILE_OPTIONS "${TORCH_CXX_FLAGS}")
  target_include_directories(cbostm_peers SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
  target_link_libraries(cbostm_peers PRIVATE ${TORCH_LIBRARIES})
else()
  if(CBOSTM_POINTNET)
    message(WARNING "cbostm: CBOSTM_POINTNET is ON but libtorch was not found (or CMake < 3.24); PointNet not built")
  endif()
  target_sources(cbostm_peers PRIVATE pointnet_unavailable.cpp)
endif()
