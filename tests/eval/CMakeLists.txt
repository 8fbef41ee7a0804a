# Tests of this part: cbostm_add_test(NAME files...)
# test_progress.cpp checks cboscan's progress bar, which lives in the tool: its one file is compiled in.
cbostm_add_test(test_metrics
  test_metrics.cpp
  test_metrics_output.cpp
  test_metrics_cli.cpp
  test_predictions_csv.cpp
  test_metrics_label_limit.cpp
  test_report.cpp
  test_progress.cpp
  ${PROJECT_SOURCE_DIR}/tools/cboscan/progress.cpp
)
target_include_directories(test_metrics PRIVATE ${PROJECT_SOURCE_DIR}/tools/cboscan)
target_link_libraries(test_metrics PRIVATE GTest::gmock fmt::fmt)
# The CLI test runs the built binary.
add_dependencies(test_metrics cboscan)
# Pose errors: the aggregation and the simulator's references (unit), and synth + eval end to end.
cbostm_add_test(test_pose_metrics test_pose_metrics.cpp test_eval_pose_cli.cpp test_record_model_cli.cpp)
target_link_libraries(test_pose_metrics PRIVATE GTest::gmock)
add_dependencies(test_pose_metrics cboscan)
