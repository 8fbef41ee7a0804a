cbostm_add_test(test_cli test_cli.cpp test_office1.cpp test_hostile_names.cpp)
add_dependencies(test_cli cboscan)
