# The one-frame API (include/cbostm/inspector.hpp).
cbostm_add_component(inspect
  SOURCES inspector.cpp inspection_json.cpp
  PUBLIC cbostm::pose
  PRIVATE cbostm::io fmt::fmt)
