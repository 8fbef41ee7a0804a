# Sources of this part are added to the cbostm library target.
target_sources(cbostm PRIVATE
  dataset.cpp
  objects.cpp
  patrol.cpp
  preview.cpp
  reference_models.cpp
  render.cpp
  scene.cpp
  sensor_model.cpp
  world.cpp
  yaml_text.cpp
)
# Preview PNGs are deflated with zlib.
find_package(ZLIB REQUIRED)
target_link_libraries(cbostm PRIVATE ZLIB::ZLIB)
