# The simulated depth camera and datasets (docs/simulator.md). Preview PNGs are deflated with zlib.
find_package(ZLIB REQUIRED)
cbostm_add_component(synth
  SOURCES
    dataset.cpp objects.cpp occlusion.cpp patrol.cpp preview.cpp reference_models.cpp render.cpp scene.cpp
    sensor_model.cpp world.cpp yaml_text.cpp
  PUBLIC cbostm::match
  PRIVATE cbostm::io ZLIB::ZLIB yaml-cpp fmt::fmt)
