# Tests of this part: cbostm_add_test(NAME files...)
cbostm_add_test(test_synth test_geometry.cpp test_dataset.cpp test_extinguisher_area.cpp test_occlusion.cpp
  test_cross_robot.cpp)
cbostm_add_test(test_reference_normals test_reference_normals.cpp)
