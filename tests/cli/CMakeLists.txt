cbostm_add_test(test_cli test_cli.cpp test_office1.cpp)
add_dependencies(test_cli cboscan)
