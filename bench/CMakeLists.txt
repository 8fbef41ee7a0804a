find_package(benchmark REQUIRED)
# Benchmark binaries are added by the files below; each compares our way with PCL's in one run.
file(GLOB CBOSTM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${CBOSTM_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE cbostm::cbostm benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  cbostm_target_options(${name})
  cbostm_link_pcl(${name})
endforeach()

# OctoMap (Debian liboctomap-dev), optional: the free-space peer of pipeline_bench
# (BM_octomap_insert_frame). Without it the bench builds without that row.
find_package(octomap QUIET)
if(octomap_FOUND)
  target_include_directories(pipeline_bench SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(pipeline_bench PRIVATE ${OCTOMAP_LIBRARIES})
  target_compile_definitions(pipeline_bench PRIVATE CBOSTM_HAVE_OCTOMAP=1)
else()
  message(STATUS "OctoMap not found: pipeline_bench without BM_octomap_insert_frame (tools/install-deps.sh)")
endif()

# fleet_load (not a Google Benchmark: a load generator against a running broker and server):
# robots per `cboscan fleet serve`, docs/fleet.md#scale. Needs libmosquitto.
if(CBOSTM_WITH_MQTT)
  add_executable(fleet_load fleet_load.cpp)
  target_link_libraries(fleet_load PRIVATE cbostm::fleet cbostm_mosquitto CLI11::CLI11 fmt::fmt)
  cbostm_target_options(fleet_load)
endif()
