# The object's pose and, for hinged objects, its opening (docs/pose.md).
cbostm_add_component(pose
  SOURCES
    hinge_wall_angle.cpp model_symmetries.cpp normals.cpp object_pose.cpp point_to_plane.cpp pose_angles.cpp
    pose_estimator.cpp pose_reference.cpp rotation_hypotheses.cpp support_plane.cpp surface_lookup.cpp
    static_fit.cpp static_registration.cpp view_coverage.cpp voxel_thin.cpp
  PUBLIC cbostm::match
  PRIVATE cbostm::io fmt::fmt)
