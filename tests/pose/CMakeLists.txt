# Tests of this part: cbostm_add_test(NAME files...)
add_library(cbostm_pose_models STATIC scene_sampling.cpp)
target_link_libraries(cbostm_pose_models PUBLIC cbostm::cbostm)
cbostm_target_options(cbostm_pose_models)

# The figures of docs/pose.md (a program, not a test: it takes minutes).
add_executable(pose_eval pose_eval.cpp)
target_link_libraries(pose_eval PRIVATE cbostm_pose_models)
cbostm_target_options(pose_eval)

cbostm_add_test(test_pose_estimator test_pose_estimator.cpp)
target_link_libraries(test_pose_estimator PRIVATE cbostm_pose_models)

cbostm_add_test(test_static_registration test_static_registration.cpp)
