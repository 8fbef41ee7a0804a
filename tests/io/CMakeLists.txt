# Tests of this part: cbostm_add_test(NAME files...)
# They use PCL (typed loaders, lzfDecompress) as an oracle against our reader and writer.
cbostm_add_test(test_io io_test_util.cpp test_read_external.cpp test_read_errors.cpp test_write_pcd.cpp test_normals.cpp
  test_read_hostile.cpp depth_test_files.cpp test_depth_read.cpp test_depth_external.cpp test_camera_intrinsics.cpp)
cbostm_link_pcl(test_io)
