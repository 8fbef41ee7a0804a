# Geometry and the per-frame hot path; Eigen only in its headers. util/ (JSON writing, atomic
# files) is private to the library and built here, the bottom of every component.
cbostm_add_component(core
  SOURCES
    area.cpp error.cpp frame_camera.cpp frame_view.cpp hinge.cpp intrinsics_estimate.cpp occupancy.cpp projection.cpp
    rotation.cpp visibility.cpp
    ../util/atomic_file.cpp ../util/json.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE fmt::fmt)
