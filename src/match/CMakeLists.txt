# The site file, the template store and spatial template matching; intrinsics files (YAML/JSON).
cbostm_add_component(match
  SOURCES
    camera_intrinsics.cpp closest_templates.cpp known_cells.cpp load_frame.cpp object_matcher.cpp ranking.cpp recorder.cpp scoring.cpp scoring_choice.cpp site.cpp site_classifier.cpp
    template_store.cpp thresholds.cpp yaml_util.cpp
  PUBLIC cbostm::core cbostm::io  # io: the PinholeIntrinsics of a robot's sensor
  PRIVATE yaml-cpp fmt::fmt)
