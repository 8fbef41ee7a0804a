cmake_minimum_required(VERSION 3.20)
project(cbostm VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Object state and pose from depth frames by spatial template matching")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BUILD_SHARED_LIBS "Build cbostm's components as shared libraries (keeps PCL, yaml-cpp, SQLite private)" ON)
option(CBOSTM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CBOSTM_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(CBOSTM_WARNINGS_AS_ERRORS "Treat warnings in our code as errors" OFF)
set(CBOSTM_SANITIZE "" CACHE STRING
    "Sanitizers for every target built here, as for -fsanitize= (e.g. address,undefined); empty = none")
option(CBOSTM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; ASan + UBSan)" OFF)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CbostmCompilerOptions)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
# Depth images (16-bit PNG and TIFF); private to the io component.
find_package(PNG REQUIRED)
find_package(TIFF 4.5 REQUIRED)  # 4.5: TIFFOpenOptions, per-handle error handlers
# Only the I/O, synthetic-frame writer and baselines touch PCL; its headers never reach ours.
# VTK is only an optional part of pcl_io that we never call, and Debian's VTK config fails without
# MPI's CMake targets; keep it out of the configure step (libpcl_io.so still links it itself).
set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters octree)
# Optional: rosbag input (src/bag) and cbostm_node (tools/cbostm_node), when Debian's ROS 1
# packages are installed.
include(CbostmRos)
include(CbostmRosNode)
# Optional: the Python bindings (python/), when pybind11, Python's headers and numpy are installed.
include(CbostmPython)
# Optional: the fleet's MQTT client (src/fleet), with libmosquitto.
include(CbostmMqtt)

# Installed binaries find cbostm's libraries without LD_LIBRARY_PATH.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

add_subdirectory(src)
add_subdirectory(tools)
if(CBOSTM_WITH_PYTHON)
  add_subdirectory(python)
endif()

if(CBOSTM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CBOSTM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/cbostmConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cbostmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cbostm)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cbostmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(EXPORT cbostmTargets NAMESPACE cbostm::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cbostm)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cbostmConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/cbostmConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cbostm)
