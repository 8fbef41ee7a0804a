# Sources of this part are added to the cbostm library target.
target_sources(cbostm PRIVATE
  metrics.cpp
  metrics_json.cpp
  metrics_tables.cpp
  model_symmetries.cpp
  pose_metrics.cpp
  pose_metrics_table.cpp
  pose_truth.cpp
  predictions_csv.cpp
  report.cpp
  report_svg.cpp
  svg.cpp
  table.cpp
)
