# The installed package, used the way another robot's code would use it: the one-frame API on a
# real Kinect frame (docs/examples/office1), linked against the classifying components only.
add_test(NAME consumer_find_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/example ${PROJECT_SOURCE_DIR}/docs/examples/office1/site.yaml
                 ${PROJECT_SOURCE_DIR}/docs/examples/office1/templates ${CBOSTM_EXTERNAL_DATA}/pcl-test-kinect/office1.pcd)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "office_door closed \\(score;frame not inspected")
