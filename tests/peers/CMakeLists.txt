# Tests of this part: cbostm_add_test(NAME files...)
# They pass with or without libtorch: PointNet cases check that it refuses to run when not built.
cbostm_add_test(test_peers
  test_esf.cpp
  test_pointnet.cpp
  test_compare.cpp
)
# The CLI case runs the built binary.
add_dependencies(test_peers cboscan)
