# The site file, the template store and spatial template matching.
cbostm_add_component(match
  SOURCES
    object_matcher.cpp ranking.cpp recorder.cpp scoring.cpp scoring_choice.cpp site.cpp site_classifier.cpp
    template_store.cpp thresholds.cpp yaml_util.cpp
  PUBLIC cbostm::core
  PRIVATE yaml-cpp fmt::fmt)
