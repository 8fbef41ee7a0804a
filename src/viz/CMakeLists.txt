# Pictures a person looks at: depth images on a fixed colour scale, with their key (docs/pictures.md).
# Drawn with cairo (libcairo2-dev), one drawing path for PNG and SVG, with real text (DejaVu Sans,
# fonts-dejavu-core); cairo stays private to this component.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
cbostm_add_component(viz
  SOURCES canvas.cpp colour_bar.cpp depth_colour.cpp depth_picture.cpp
  PUBLIC cbostm::core
  PRIVATE PkgConfig::CAIRO fmt::fmt)
