find_package(GTest REQUIRED)
include(GoogleTest)

# Real frames recorded outside this project (read-only, beside the checkout).
set(CBOSTM_EXTERNAL_DATA "${PROJECT_SOURCE_DIR}/../shared/data/external" CACHE PATH
    "Folder of externally recorded point clouds used by tests and benchmarks")

# Shared helpers for tests: realistic organised frames made in code.
add_library(cbostm_test_support STATIC support/test_frames.cpp support/run_command.cpp support/template_fixtures.cpp)
# Tests may reach the library's private helpers (src/util, src/match) to test them directly.
target_include_directories(cbostm_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cbostm_test_support PUBLIC cbostm::cbostm GTest::gtest)
cbostm_target_options(cbostm_test_support)

function(cbostm_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE cbostm_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CBOSTM_EXTERNAL_DATA="${CBOSTM_EXTERNAL_DATA}"
    CBOSTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CBOSTM_CBOSCAN="$<TARGET_FILE:cboscan>")
  cbostm_target_options(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(eval)
add_subdirectory(synth)
add_subdirectory(viz)
add_subdirectory(cli)
add_subdirectory(pose)
add_subdirectory(map)
add_subdirectory(fleet)
add_subdirectory(peers)
add_subdirectory(consumer)
add_subdirectory(bag)
add_subdirectory(fuzz)
add_subdirectory(ros)
if(CBOSTM_WITH_PYTHON)
  add_subdirectory(python)
endif()
