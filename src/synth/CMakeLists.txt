# The simulated depth camera and datasets (docs/simulator.md); previews are drawn by viz.
cbostm_add_component(synth
  SOURCES
    dataset.cpp mount_drift.cpp objects.cpp occlusion.cpp patrol.cpp reference_models.cpp render.cpp scene.cpp
    sensor_model.cpp world.cpp yaml_text.cpp
  PUBLIC cbostm::match cbostm::viz
  PRIVATE cbostm::io yaml-cpp fmt::fmt)
