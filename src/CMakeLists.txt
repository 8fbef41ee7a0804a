# cbostm is built as components, one library each, so that a robot links what it uses:
#   core     frame, frame view, area, grid, occupancy, signature, rotations    Eigen only
#   io       reading and writing frames, depth images          PCL, libpng, libtiff private
#   match    site file, template store, classifier, rejection, recording      yaml-cpp private
#   pose     pose estimator, references, the object's pose and opening
#   inspect  the one-frame API: frame + sensor pose in, every object's answer out
#   map      anomaly rules, semantic map, patrol loop                         SQLite private
#   fleet    (map <- fleet) robots' outboxes to a central map through MQTT    libmosquitto private (optional)
#   eval     metrics, reports, the evaluation protocol
#   viz      pictures: depth images on a fixed colour scale, with their key  cairo private
#   synth    the simulator
#   peers    ESF + nearest neighbour, PointNet                                PCL features, libtorch private
#   bag      frames and their TF out of ROS 1 bags              rosbag_storage, tf2 private (optional)
# Dependencies point one way: core <- io <- match <- pose <- inspect <- map, eval <- peers; io <- bag;
# core <- viz <- synth.
# cbostm::cbostm is all of them. Public headers need Eigen and the standard library only.
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/include/cbostm/version.hpp @ONLY)

set(CBOSTM_COMPONENTS "" CACHE INTERNAL "")

# cbostm_add_component(NAME SOURCES ... [PUBLIC deps...] [PRIVATE deps...])
function(cbostm_add_component name)
  cmake_parse_arguments(C "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target cbostm_${name})
  add_library(${target} ${C_SOURCES})
  add_library(cbostm::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} VERSION ${PROJECT_VERSION}
                        SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${C_PUBLIC} PRIVATE ${C_PRIVATE})
  # Each component names every library it uses: an undefined symbol is a link error here, not in
  # the program of whoever links it.
  if(BUILD_SHARED_LIBS AND NOT APPLE)
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
  cbostm_target_options(${target})
  install(TARGETS ${target} EXPORT cbostmTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(CBOSTM_COMPONENTS ${CBOSTM_COMPONENTS} ${target} CACHE INTERNAL "")
endfunction()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(viz)
add_subdirectory(match)
add_subdirectory(pose)
add_subdirectory(inspect)
add_subdirectory(eval)
add_subdirectory(map)
add_subdirectory(synth)
add_subdirectory(peers)
add_subdirectory(bag)
add_subdirectory(fleet)

# The umbrella: every component.
add_library(cbostm INTERFACE)
add_library(cbostm::cbostm ALIAS cbostm)
target_link_libraries(cbostm INTERFACE ${CBOSTM_COMPONENTS})
install(TARGETS cbostm EXPORT cbostmTargets)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/cbostm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/cbostm/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cbostm)
