# Tests of this part: cbostm_add_test(NAME files...)
# The patrolled site made in code, shared by the patrol tests.
add_library(cbostm_patrol_scene STATIC patrol_scene.cpp)
target_link_libraries(cbostm_patrol_scene PUBLIC cbostm_test_support PRIVATE fmt::fmt)
cbostm_target_options(cbostm_patrol_scene)

cbostm_add_test(test_anomaly test_anomaly.cpp)
cbostm_add_test(test_semantic_map test_semantic_map.cpp)
target_link_libraries(test_semantic_map PRIVATE SQLite::SQLite3 yaml-cpp)
cbostm_add_test(test_patrol_input test_patrol_input.cpp)
cbostm_add_test(test_patrol test_patrol.cpp)
target_link_libraries(test_patrol PRIVATE cbostm_patrol_scene SQLite::SQLite3)
cbostm_add_test(test_patrol_pose test_patrol_pose.cpp)
