# Frames on and off disk: PCD and PLY, parsed by our own readers; PCL (its LZF codec, the writers'
# layout) stays private to this component. Depth images: PNG through libpng, TIFF through libtiff
# (both private), PGM by our own parser.
cbostm_add_component(io
  SOURCES
    cloud_xyz.cpp input_bytes.cpp input_file.cpp message_text.cpp pcd_ascii.cpp pcd_header.cpp pcd_read.cpp
    pcd_write.cpp ply_header.cpp ply_read.cpp read_frame.cpp read_limits.cpp scratch_buffer.cpp
    depth_convention.cpp depth_to_frame.cpp image_size.cpp pgm_read.cpp png_read.cpp png_write.cpp
    read_depth_frame.cpp read_depth_image.cpp tiff_read.cpp
  PUBLIC cbostm::core
  PRIVATE fmt::fmt PNG::PNG TIFF::TIFF)
cbostm_link_pcl(cbostm_io)
