# Tests of this part: cbostm_add_test(NAME files...)
cbostm_add_test(test_metrics
  test_metrics.cpp
  test_metrics_output.cpp
  test_metrics_cli.cpp
  test_predictions_csv.cpp
  test_report.cpp
)
# The CLI test runs the built binary.
add_dependencies(test_metrics cboscan)
target_link_libraries(test_metrics PRIVATE GTest::gmock)
