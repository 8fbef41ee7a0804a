# The semantic map (SQLite, private to this component), the anomaly rules and the patrol loop.
cbostm_add_component(map
  SOURCES
    anomaly.cpp bag_truth.cpp fleet_merge.cpp map_doc.cpp map_export.cpp map_lock.cpp map_outbox.cpp map_schema.cpp patrol_input.cpp patrol_runner.cpp
    semantic_map.cpp site_alerts.cpp sqlite_util.cpp
  PUBLIC cbostm::inspect
  PRIVATE cbostm::io SQLite::SQLite3 yaml-cpp fmt::fmt)
