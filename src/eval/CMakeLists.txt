# Sources of this part are added to the cbostm library target.
target_sources(cbostm PRIVATE
  metrics.cpp
  metrics_json.cpp
  metrics_tables.cpp
  predictions_csv.cpp
  report.cpp
  report_svg.cpp
  svg.cpp
  table.cpp
)
