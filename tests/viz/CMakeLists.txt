# Tests of this part: the pictures are decoded again (libpng's simplified API) and their pixels read.
cbostm_add_test(test_viz test_depth_picture.cpp)
target_link_libraries(test_viz PRIVATE PNG::PNG)
