# Metrics, reports and the evaluation protocol of `cboscan eval` (docs/metrics.md).
cbostm_add_component(eval
  SOURCES
    dataset.cpp evaluation.cpp metrics.cpp metrics_json.cpp metrics_tables.cpp pose_metrics.cpp
    inspection_picture.cpp pose_metrics_table.cpp pose_truth.cpp predictions_csv.cpp report.cpp report_svg.cpp
    registration_metrics.cpp score_distribution.cpp svg.cpp table.cpp
  PUBLIC cbostm::inspect cbostm::viz
  PRIVATE cbostm::io yaml-cpp fmt::fmt)
