# Sources of this part are added to the cbostm library target.
target_sources(cbostm PRIVATE
  anomaly.cpp
  map_doc.cpp
  map_export.cpp
  map_lock.cpp
  map_schema.cpp
  patrol_input.cpp
  patrol_runner.cpp
  semantic_map.cpp
  sqlite_util.cpp
)
# The semantic map is an SQLite database; SQLite stays private to the library.
target_link_libraries(cbostm PRIVATE SQLite::SQLite3)
