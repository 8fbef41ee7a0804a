# Fuzzing the readers of untrusted files (docs/fuzzing.md).
#
# Always: replay_corpus, a small driver that feeds every file of the seed and regression corpora
# through the readers, registered as the CTest test fuzz_corpus_replay (no clang needed).
# With -DCBOSTM_FUZZ=ON and clang: the libFuzzer targets, built with ASan, UBSan and coverage
# instrumentation (tools/fuzz.sh builds and runs them): fuzz_pcd, fuzz_ply and the depth image
# targets fuzz_png, fuzz_tiff, fuzz_pgm over the frame reader sources (libpng and libtiff are the
# system's, not instrumented), fuzz_site, fuzz_template and fuzz_predictions over those readers' sources, and
# with ROS (CBOSTM_WITH_ROS) fuzz_bag over the bag component's sources (a rosbag::Bag per input) and
# fuzz_bag_messages over the same sources in memory (the framing check, the length checks and
# the message decoders; no rosbag_storage, thousands of inputs a second).
set(CBOSTM_FUZZ_FRAME_TARGETS pcd ply png tiff pgm)
set(CBOSTM_FUZZ_FILE_TARGETS site template predictions)
set(CBOSTM_FUZZ_TARGETS ${CBOSTM_FUZZ_FRAME_TARGETS} ${CBOSTM_FUZZ_FILE_TARGETS})
if(CBOSTM_WITH_ROS)
  list(APPEND CBOSTM_FUZZ_TARGETS bag bag_messages)
endif()

add_executable(replay_corpus replay_corpus.cpp fuzz_input.cpp fuzz_file_input.cpp fuzz_bag_input.cpp)
target_link_libraries(replay_corpus PRIVATE cbostm::cbostm)
if(CBOSTM_WITH_ROS)
  # The bag component's own headers (src/bag): the record check and serialized_messages.hpp.
  target_sources(replay_corpus PRIVATE fuzz_bag_messages_input.cpp)
  target_include_directories(replay_corpus PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(replay_corpus PRIVATE CBOSTM_FUZZ_BAG_MESSAGES=1)
endif()
cbostm_target_options(replay_corpus)
set(replay_dirs)
foreach(t ${CBOSTM_FUZZ_TARGETS})
  list(APPEND replay_dirs ${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
endforeach()
add_test(NAME fuzz_corpus_replay COMMAND replay_corpus ${replay_dirs})

if(CBOSTM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CBOSTM_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14")
  endif()
  set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  # The readers' sources, instrumented; the rest of the library is not needed to read a frame.
  file(GLOB reader_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/io/*.cpp)
  list(FILTER reader_sources EXCLUDE REGEX "(pcd|png)_write\\.cpp$")
  list(APPEND reader_sources ${PROJECT_SOURCE_DIR}/src/core/error.cpp)
  add_library(cbostm_readers_fuzz STATIC ${reader_sources})
  target_include_directories(cbostm_readers_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(cbostm_readers_fuzz PUBLIC cxx_std_20)
  target_compile_options(cbostm_readers_fuzz PUBLIC ${sanitize} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(cbostm_readers_fuzz PUBLIC -fsanitize=address,undefined)
  # PNG and TIFF: the depth image readers (src/io/png_read.cpp, tiff_read.cpp) are among the sources.
  target_link_libraries(cbostm_readers_fuzz PUBLIC Eigen3::Eigen fmt::fmt PNG::PNG TIFF::TIFF)
  cbostm_target_options(cbostm_readers_fuzz)
  cbostm_link_pcl(cbostm_readers_fuzz)
  # The site, template and predictions readers with what they call, instrumented the same way.
  set(file_reader_sources match/site.cpp match/camera_intrinsics.cpp match/yaml_util.cpp match/template_store.cpp core/rotation.cpp
      core/area.cpp core/hinge.cpp core/occupancy.cpp core/visibility.cpp core/frame_view.cpp core/error.cpp util/atomic_file.cpp
      eval/predictions_csv.cpp)
  list(TRANSFORM file_reader_sources PREPEND ${PROJECT_SOURCE_DIR}/src/)
  add_library(cbostm_file_readers_fuzz STATIC ${file_reader_sources})
  target_include_directories(cbostm_file_readers_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(cbostm_file_readers_fuzz PUBLIC cxx_std_20)
  target_compile_options(cbostm_file_readers_fuzz PUBLIC ${sanitize} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(cbostm_file_readers_fuzz PUBLIC -fsanitize=address,undefined)
  target_link_libraries(cbostm_file_readers_fuzz PUBLIC Eigen3::Eigen fmt::fmt yaml-cpp)
  cbostm_target_options(cbostm_file_readers_fuzz)
  if(CBOSTM_WITH_ROS)
    # The bag component's sources over the instrumented frame readers; rosbag_storage and tf2 are
    # Debian's (not instrumented), their exceptions are what the target checks are all caught.
    file(GLOB bag_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/bag/*.cpp)
    list(FILTER bag_sources EXCLUDE REGEX "ros_bag_unavailable\\.cpp$")
    add_library(cbostm_bag_fuzz STATIC ${bag_sources})
    set_source_files_properties(${PROJECT_SOURCE_DIR}/src/bag/ros_bag_file.cpp ${PROJECT_SOURCE_DIR}/src/bag/serialized_messages.cpp
                                TARGET_DIRECTORY cbostm_bag_fuzz PROPERTIES COMPILE_OPTIONS "-std=c++17")
    target_compile_options(cbostm_bag_fuzz PRIVATE -fsanitize=fuzzer-no-link)
    target_link_libraries(cbostm_bag_fuzz PUBLIC cbostm_readers_fuzz cbostm_ros_bag)
    cbostm_target_options(cbostm_bag_fuzz)
  endif()
  foreach(t ${CBOSTM_FUZZ_TARGETS})
    if(t STREQUAL "bag")
      add_executable(fuzz_bag fuzz_reader.cpp fuzz_input.cpp fuzz_bag_input.cpp)
      target_compile_definitions(fuzz_bag PRIVATE CBOSTM_FUZZ_FORMAT="bag" CBOSTM_FUZZ_FRAME=0 CBOSTM_FUZZ_BAG=1)
      target_link_libraries(fuzz_bag PRIVATE cbostm_bag_fuzz)
    elseif(t STREQUAL "bag_messages")
      add_executable(fuzz_bag_messages fuzz_reader.cpp fuzz_input.cpp fuzz_bag_messages_input.cpp)
      target_compile_definitions(fuzz_bag_messages PRIVATE CBOSTM_FUZZ_FORMAT="bag_messages" CBOSTM_FUZZ_FRAME=0
                                                           CBOSTM_FUZZ_BAG_MESSAGES=1)
      target_link_libraries(fuzz_bag_messages PRIVATE cbostm_bag_fuzz)
    elseif(t IN_LIST CBOSTM_FUZZ_FRAME_TARGETS)
      add_executable(fuzz_${t} fuzz_reader.cpp fuzz_input.cpp)
      target_compile_definitions(fuzz_${t} PRIVATE CBOSTM_FUZZ_FORMAT="${t}" CBOSTM_FUZZ_FRAME=1)
      target_link_libraries(fuzz_${t} PRIVATE cbostm_readers_fuzz)
    else()
      add_executable(fuzz_${t} fuzz_reader.cpp fuzz_file_input.cpp)
      target_compile_definitions(fuzz_${t} PRIVATE CBOSTM_FUZZ_FORMAT="${t}" CBOSTM_FUZZ_FRAME=0)
      target_link_libraries(fuzz_${t} PRIVATE cbostm_file_readers_fuzz)
    endif()
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    cbostm_target_options(fuzz_${t})
  endforeach()
endif()
