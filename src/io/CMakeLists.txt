# Sources of this part are added to the cbostm library target.
target_sources(cbostm PRIVATE
  cloud_xyz.cpp
  pcd_header.cpp
  pcd_read.cpp
  pcd_write.cpp
  pcl_quiet.cpp
  ply_read.cpp
  read_frame.cpp
  scratch_buffer.cpp
)
