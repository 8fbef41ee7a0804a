# Frames on and off disk: PCD and PLY. PCL stays private to this component.
cbostm_add_component(io
  SOURCES
    cloud_xyz.cpp pcd_header.cpp pcd_read.cpp pcd_write.cpp pcl_quiet.cpp ply_read.cpp read_frame.cpp
    scratch_buffer.cpp
  PUBLIC cbostm::core
  PRIVATE fmt::fmt)
cbostm_link_pcl(cbostm_io)
