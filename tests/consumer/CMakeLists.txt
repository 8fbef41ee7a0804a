# The installed package, used the way another robot's code would use it.
add_test(NAME consumer_find_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/example)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "full \\(score 1.00")
