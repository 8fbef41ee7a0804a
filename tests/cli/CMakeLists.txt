cbostm_add_test(test_cli test_cli.cpp test_office1.cpp test_hostile_names.cpp test_depth_cli.cpp test_synth_cli.cpp
  test_show_cli.cpp)
# The whole sample dataset through the CLI and the library (a few minutes on 2 cores).
cbostm_add_test(test_inspector_cli test_inspector_cli.cpp)
add_dependencies(test_inspector_cli cboscan)
add_dependencies(test_cli cboscan)
