# Tests of this part: cbostm_add_test(NAME files...)
cbostm_add_test(test_synth test_geometry.cpp test_dataset.cpp)
