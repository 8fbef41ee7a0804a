# The Python package `cbostm` (docs/python.md): cbostm/*.py and the compiled cbostm/_cbostm, laid
# out in <build>/python so that PYTHONPATH=<build>/python imports it as it will be installed.
set(CBOSTM_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/cbostm)

# NO_EXTRAS: no LTO or stripping, as for the library itself.
pybind11_add_module(_cbostm MODULE NO_EXTRAS
  src/module.cpp src/error.cpp src/pose_arg.cpp src/points_array.cpp src/depth_array.cpp src/results.cpp
  src/site.cpp src/frame_file.cpp src/inspector.cpp src/record.cpp src/semantic_map.cpp)
target_link_libraries(_cbostm PRIVATE cbostm::inspect cbostm::map cbostm::match cbostm::io fmt::fmt)
cbostm_target_options(_cbostm)
# The build tree's RPATH (CMake's own, absolute) reaches build/src/*; the installed module finds the
# libraries relative to itself, wherever the prefix is.
file(RELATIVE_PATH _py_to_lib "/prefix/${CBOSTM_PYTHON_INSTALL_DIR}/cbostm" "/prefix/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(_cbostm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CBOSTM_PYTHON_PACKAGE_DIR}
                      INSTALL_RPATH "$ORIGIN/${_py_to_lib}")

# The pure-Python part, copied (configure_file re-runs when a source changes).
set(_py_sources __init__.py results.py _cbostm.pyi py.typed)
foreach(f ${_py_sources})
  configure_file(cbostm/${f} ${CBOSTM_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
  list(APPEND _py_built ${CBOSTM_PYTHON_PACKAGE_DIR}/${f})
endforeach()

install(TARGETS _cbostm LIBRARY DESTINATION ${CBOSTM_PYTHON_INSTALL_DIR}/cbostm)
install(FILES ${_py_built} DESTINATION ${CBOSTM_PYTHON_INSTALL_DIR}/cbostm)
