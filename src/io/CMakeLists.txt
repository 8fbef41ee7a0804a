# Sources of this part are added to the cbostm library target.
target_sources(cbostm PRIVATE
  cloud_xyz.cpp
  input_bytes.cpp
  message_text.cpp
  pcd_ascii.cpp
  pcd_header.cpp
  pcd_read.cpp
  pcd_write.cpp
  ply_header.cpp
  ply_read.cpp
  read_frame.cpp
  read_limits.cpp
  scratch_buffer.cpp
)
