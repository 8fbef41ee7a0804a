# libcbostm: the core needs Eigen only; PCL, yaml-cpp and fmt are private to the .cpp files.
add_library(cbostm)
add_library(cbostm::cbostm ALIAS cbostm)

configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/include/cbostm/version.hpp @ONLY)

target_sources(cbostm PRIVATE
  area.cpp
  classifier.cpp
  scoring_choice.cpp
  dataset.cpp
  error.cpp
  json.cpp
  object_pose.cpp
  occupancy.cpp
  pose.cpp
  recorder.cpp
  site.cpp
  atomic_file.cpp
  template_store.cpp
  yaml_util.cpp
)
add_subdirectory(io)
add_subdirectory(eval)
add_subdirectory(synth)
add_subdirectory(pose)
add_subdirectory(map)
add_subdirectory(peers)

target_include_directories(cbostm PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(cbostm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(cbostm PUBLIC cxx_std_20)
target_link_libraries(cbostm PUBLIC Eigen3::Eigen PRIVATE yaml-cpp fmt::fmt)
cbostm_target_options(cbostm)
cbostm_link_pcl(cbostm)
set_target_properties(cbostm PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

install(TARGETS cbostm EXPORT cbostmTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/cbostm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/cbostm/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cbostm)
