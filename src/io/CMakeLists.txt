# Frames on and off disk: PCD and PLY, parsed by our own readers; PCL (its LZF codec, the writers'
# layout) stays private to this component.
cbostm_add_component(io
  SOURCES
    cloud_xyz.cpp input_bytes.cpp message_text.cpp pcd_ascii.cpp pcd_header.cpp pcd_read.cpp pcd_write.cpp
    ply_header.cpp ply_read.cpp read_frame.cpp read_limits.cpp scratch_buffer.cpp
  PUBLIC cbostm::core
  PRIVATE fmt::fmt)
cbostm_link_pcl(cbostm_io)
