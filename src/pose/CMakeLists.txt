# Sources of this part are added to the cbostm library target.
target_sources(cbostm PRIVATE
  normals.cpp
  point_to_plane.cpp
  pose_angles.cpp
  hinge_wall_angle.cpp
  pose_estimator.cpp
  pose_reference.cpp
  rotation_hypotheses.cpp
  support_plane.cpp
  surface_lookup.cpp
  view_coverage.cpp
  voxel_thin.cpp
)
